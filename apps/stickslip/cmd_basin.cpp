// stickslip basin: basin stability (integrate/basin.hpp): sample initial states in a box (or read
// them), integrate each to its attractor, classify, and report each attractor's fraction with its
// standard error, optionally along a parameter. Threads, or MPI processes under mpirun
// (distributed.hpp); --checkpoint/--resume. Writes summary.json, samples.csv and two figures.
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "distributed.hpp"
#include "stickslip/integrate/basin.hpp"
#include "stickslip/io/results_json.hpp"

namespace stickslip::cli {
namespace {

struct BasinArgs {
  std::size_t samples = 1000;
  long long seed = 1;
  std::vector<std::string> boxes;
  std::string initial_states;
  std::string param;
  double from = std::nan(""), to = std::nan("");
  std::size_t n = 11;
  double t_end = 500, rtol = 1e-8, match_tol = 1e-3;
  std::string method = "auto";
  std::size_t chunk = 32;
  int threads = 0;
  std::string checkpoint;
  bool resume = false, no_figures = false;
  std::string plane;
};

// "NAME:LO:HI".
BasinBox parse_box(const std::string& text) {
  const auto a = text.find(':'), b = text.rfind(':');
  if (a == std::string::npos || a == b)
    throw InputError(fmt::format("--box '{}' is not NAME:LO:HI (e.g. y:0:0.002)", text));
  return {text.substr(0, a), parse_finite(text.substr(a + 1, b - a - 1), "--box " + text.substr(0, a) + " LO"),
          parse_finite(text.substr(b + 1), "--box " + text.substr(0, a) + " HI")};
}

// One column per state name (any order; others are refused), one row per sample; a state without
// a column starts at the model's initial state (as an unboxed state does), not at 0.
std::vector<Eigen::VectorXd> read_initial_states(const std::string& file, const Parameters& p) {
  const ModelInfo& model = p.model().info();
  const Eigen::VectorXd initial = paper_initial_state(p);
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("--initial-states {}: cannot be read (does it exist?)", file));
  std::string line;
  if (!std::getline(in, line)) throw InputError(fmt::format("{}:1: empty file (allowed: a header of state names, then rows)", file));
  std::vector<int> col_state;
  std::vector<bool> seen(std::size_t(model.dim()), false);
  {
    std::stringstream ss(line);
    std::string name;
    while (std::getline(ss, name, ',')) {
      while (!name.empty() && (name.back() == '\r' || name.back() == ' ')) name.pop_back();
      while (!name.empty() && name.front() == ' ') name.erase(0, 1);
      int i = -1;
      try {
        i = model.state_index(name);
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}:1: column '{}': {}", file, name, e.what()));
      }
      if (seen[std::size_t(i)]) throw InputError(fmt::format("{}:1: column '{}' is given twice", file, name));
      seen[std::size_t(i)] = true;
      col_state.push_back(i);
    }
  }
  std::vector<Eigen::VectorXd> out;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    std::stringstream ss(line);
    std::string cell;
    Eigen::VectorXd w = initial;
    std::size_t c = 0;
    while (std::getline(ss, cell, ',')) {
      if (c >= col_state.size())
        throw InputError(fmt::format("{}:{}: more values than the {} columns of the header", file, lineno, col_state.size()));
      while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
      w[col_state[c]] = parse_finite(cell, fmt::format("{}:{}: column {}", file, lineno, c + 1));
      ++c;
    }
    if (c != col_state.size())
      throw InputError(fmt::format("{}:{}: {} values (allowed: {}, one per column of the header)", file, lineno, c,
                                   col_state.size()));
    out.push_back(w);
  }
  if (out.empty()) throw InputError(fmt::format("{}: no rows (allowed: at least one initial state)", file));
  return out;
}

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "basin", "Basin stability: sample initial states, integrate each to its attractor, and report "
               "each attractor's fraction with its standard error (optionally along a parameter); "
               "threads, or MPI processes under mpirun");
  auto opt = std::make_shared<CommonOptions>();
  auto a = std::make_shared<BasinArgs>();
  add_count_option(*sub, "--samples", a->samples, "Initial states per parameter value", 1, 100'000'000);
  add_count_option(*sub, "--seed", a->seed, "Seed of the samples (sample i depends on the seed and i alone)", 0,
                   std::numeric_limits<long long>::max());
  sub->add_option("--box", a->boxes, "Sampling box of one state NAME:LO:HI, uniform (repeatable; other "
                                     "states start at the model's initial state)")
      ->take_all();
  sub->add_option("--initial-states", a->initial_states,
                  "CSV file of initial states (a header of state names, one row per sample) instead of --box; "
                  "a state without a column starts at the model's initial state");
  sub->add_option("--param", a->param, "Parameter of a study (with --from, --to, --n)");
  add_number_option(*sub, "--from", a->from, "First value of the study");
  add_number_option(*sub, "--to", a->to, "Last value of the study");
  add_count_option(*sub, "--n", a->n, "Values of the study", 1, 100'000);
  add_number_option(*sub, "--t-end", a->t_end, "Simulated time allowed per sample [s]; a sample stops once decided");
  add_number_option(*sub, "--rtol", a->rtol, "Relative tolerance (1e-14 .. 1e-2)");
  sub->add_option("--method", a->method, "auto, explicit (= dopri5), dop853, implicit (= rodas4) or rodas5p")
      ->capture_default_str();
  add_number_option(*sub, "--match-tol", a->match_tol,
                    "Relative difference of period and amplitude below which two cycles are one attractor");
  add_count_option(*sub, "--chunk", a->chunk, "Samples per unit of work and of the checkpoint", 1, 1'000'000);
  add_count_option(*sub, "--threads", a->threads, "Threads per process (0: all cores, 1 per process under mpirun)",
                   0, 1024);
  sub->add_option("--checkpoint", a->checkpoint,
                  "Folder that keeps the finished chunks (for --resume): new or empty, or this run's "
                  "(its run.key) with --resume; not inside --out");
  sub->add_flag("--resume", a->resume, "Finish the run of --checkpoint, computing only the unfinished chunks");
  sub->add_option("--plane", a->plane, "The two states of the basin picture, A,B (default: the first two boxed)");
  sub->add_flag("--no-figures", a->no_figures, "Write data only (no matplotlib)");
  add_common_options(*sub, *opt);
  sub->callback([opt, a] {
    // Every check before any work, on every process (distributed.hpp).
    std::optional<Parameters> p_;
    std::optional<BasinPlan> plan_;
    int plane[2] = {-1, -1};
    check_on_every_process([&] {
      p_.emplace(resolve(*opt));
      const Parameters& p = *p_;
      const ModelInfo& model = p.model().info();
      BasinOptions o;
      o.samples = a->samples;
      o.seed = static_cast<std::uint64_t>(a->seed);
      for (const std::string& b : a->boxes) o.boxes.push_back(parse_box(b));
      if (!a->initial_states.empty()) o.initial_states = read_initial_states(a->initial_states, p);
      if (!a->param.empty()) {
        if (std::isnan(a->from) || std::isnan(a->to))
          throw InputError("--param needs --from and --to (and --n, default 11)");
        o.param = a->param;
        o.from = a->from;
        o.to = a->to;
        o.n = a->n;
      }
      o.t_end = a->t_end;
      o.integrate.rtol = a->rtol;
      o.integrate.method = method_from_name(a->method);
      o.match_tol = a->match_tol;
      o.chunk = a->chunk;
      o.threads = default_threads(a->threads);
      check_checkpoint_option(a->checkpoint, a->resume, opt->out);
      plan_.emplace(p, o);
      if (!a->plane.empty()) {
        const auto c = a->plane.find(',');
        if (c == std::string::npos) throw InputError(fmt::format("--plane '{}' is not A,B (two state names)", a->plane));
        plane[0] = model.state_index(a->plane.substr(0, c));
        plane[1] = model.state_index(a->plane.substr(c + 1));
      } else {
        for (std::size_t b = 0; b < o.boxes.size() && b < 2; ++b) plane[b] = model.state_index(o.boxes[b].state);
        if (plane[1] < 0) {
          plane[0] = 0;
          plane[1] = model.dim() > 1 ? 1 : 0;
          if (plane[0] == plane[1] && plane[0] >= 0 && !o.boxes.empty()) plane[0] = model.state_index(o.boxes[0].state);
        }
      }
    });
    const Parameters& p = *p_;
    const ModelInfo& model = p.model().info();
    const BasinPlan& plan = *plan_;
    const BasinOptions& o = plan.options();
    start_computation();
    const auto chunks = run_plan(plan, "basin", opt->quiet, a->checkpoint, a->resume);
    if (!is_output_rank()) return;  // the other processes of an MPI job write nothing
    const BasinResult r = plan.assemble(chunks);

    // samples.csv: one row per (value, sample): the value, the sample, its initial state, label,
    // kind (0 equilibrium, 1 cycle, 2 undecided), the attractor's measures, how it was decided.
    CsvTable t;
    std::vector<double> value, sample, label, kind, period, amp, stick, minvr, decided, tused, steps, linear, status;
    std::vector<Eigen::VectorXd> w0s;
    for (const BasinPoint& pt : r.points)
      for (std::size_t i = 0; i < pt.results.size(); ++i) {
        const BasinSample& s = pt.results[i];
        value.push_back(pt.param_value);
        sample.push_back(double(i));
        w0s.push_back(r.initial_states[i]);
        label.push_back(s.label);
        kind.push_back(s.kind == AttractorKind::equilibrium ? 0 : s.kind == AttractorKind::cycle ? 1 : 2);
        period.push_back(s.period);
        amp.push_back(s.amplitude);
        stick.push_back(s.stick_fraction);
        minvr.push_back(s.min_vr);
        decided.push_back(s.decided_at);
        tused.push_back(s.t_used);
        steps.push_back(s.steps);
        linear.push_back(s.linear ? 1 : 0);
        status.push_back(double(static_cast<int>(s.status)));
      }
    const std::string pname = o.param.empty() ? "param_value" : plan.options().param;
    const std::string punit = o.param.empty() ? "" : p.set().info(p.index(o.param)).unit;
    t.add_column(pname, punit, value);
    t.add_column("sample", "", sample);
    add_state_columns(t, model, w0s);
    t.add_column("label", "", label);
    t.add_column("kind", "", kind);
    t.add_column("period", "s", period);
    t.add_column("amplitude", model.states.front().unit, amp);
    t.add_column("stick_fraction", "", stick);
    t.add_column("min_vr", "m/s", minvr);
    t.add_column("decided_at", "s", decided);
    t.add_column("t_used", "s", tused);
    t.add_column("steps", "", steps);
    t.add_column("linear_rule", "", linear);
    t.add_column("status", "", status);

    nlohmann::json summary = basin_json(r, plan);
    summary["plane"] = {model.states[std::size_t(plane[0])].name, model.states[std::size_t(plane[1])].name};
    summary["processes"] = process_count();
    summary["threads"] = plan.options().threads;
    summary["model"] = model_json(model);
    summary["parameters"] = parameters_json(p);
    summary["metadata"] = metadata_json("basin", p, argv());
    summary["metadata"]["seeds"] = {o.seed};
    Outputs out;
    out.add_csv("samples.csv", t);
    std::string text;
    for (const BasinPoint& pt : r.points) {
      if (!o.param.empty()) text += fmt::format("{} = {}: ", pname, format_double(pt.param_value));
      std::string parts;
      for (const BasinAttractor& at : pt.attractors)
        parts += fmt::format("{}{} {} {:.4f} +- {:.4f}", parts.empty() ? "" : ", ",
                             at.kind == AttractorKind::equilibrium ? "equilibrium" : "cycle", at.label, at.fraction,
                             at.standard_error);
      text += fmt::format("{} samples: {}; undecided {:.4f}\n", pt.samples, parts.empty() ? "none decided" : parts,
                          pt.undecided);
    }
    const bool figures = !a->no_figures && !opt->out.empty(), quiet = opt->quiet;
    out.commit(*opt, summary, text, [&](const std::filesystem::path& staging) {
      if (figures) draw_figures("basin", staging, {"basin_fractions", "basin_plane"}, quiet);
    });
  });
}

STICKSLIP_COMMAND(62, setup);

}  // namespace
}  // namespace stickslip::cli
