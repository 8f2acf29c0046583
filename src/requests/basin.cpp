#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "stickslip/io/config.hpp"
#include "stickslip/requests/basin.hpp"
#include "stickslip/sweep/chunks.hpp"

namespace stickslip {

using R = BasinRequest;

const FieldTable<BasinRequest>& BasinRequest::fields() {
  static const FieldTable<R> t = {
      {&R::samples, {.name = "samples", .meaning = "Initial states per parameter value", .min = 1,
                     .max = 100'000'000}},
      {&R::seed, {.name = "seed", .meaning = "Seed of the samples (sample i depends on the seed and i alone)",
                  .min = 0, .max = std::numeric_limits<long long>::max()}},
      {&R::box, {.name = "box",
                 .meaning = "Sampling box of one state NAME:LO:HI, uniform (repeatable; other states start at "
                            "the model's initial state)",
                 .allowed = "NAME:LO:HI with a state of the model, finite LO <= HI (Python: {NAME: (LO, HI)})"}},
      {&R::initial_states_file,
       {.name = "initial_states_file",
        .meaning = "CSV file of initial states (a header of state names, one row per sample) instead of `box`; "
                   "a state without a column starts at the model's initial state",
        .cli = "--initial-states", .fronts = FrontEnds::cli}},
      {&R::initial_states, {.name = "initial_states",
                            .meaning = "Initial states instead of box, an array of shape (samples, states)",
                            .allowed = "finite values, one column per state", .fronts = FrontEnds::python}},
      {&R::param, {.name = "param", .meaning = "Parameter of a study (with `from`, `to`, `n`)",
                   .allowed = "a parameter of the model"}},
      {&R::from, {.name = "from", .meaning = "First value of the study", .allowed = "finite", .python = "start"}},
      {&R::to, {.name = "to", .meaning = "Last value of the study", .allowed = "finite", .python = "stop"}},
      {&R::n, {.name = "n", .meaning = "Values of the study", .min = 1, .max = 100'000}},
      {&R::t_end, {.name = "t_end", .meaning = "Simulated time allowed per sample [s]; a sample stops once decided",
                   .unit = "s", .allowed = "finite, > 0"}},
      {&R::rtol, {.name = "rtol", .meaning = "Relative tolerance (1e-14 .. 1e-2)",
                  .allowed = "1e-14 <= rtol <= 1e-2"}},
      {&R::method, {.name = "method", .meaning = "auto, explicit (= dopri5), dop853, implicit (= rodas4) or rodas5p",
                    .allowed = "auto, explicit, dop853, implicit, rodas5p"}},
      {&R::match_tol, {.name = "match_tol",
                       .meaning = "Relative difference of period and amplitude below which two cycles are one "
                                  "attractor",
                       .allowed = "0 < match_tol < 0.1"}},
      {&R::chunk, {.name = "chunk", .meaning = "Samples per unit of work and of the checkpoint", .min = 1,
                   .max = 1'000'000}},
      {&R::threads, {.name = "threads", .meaning = "Threads per process (0: all cores, 1 per process under mpirun)",
                     .min = 0, .max = 1024}},
      {&R::checkpoint, {.name = "checkpoint",
                        .meaning = "Folder that keeps the finished chunks (for --resume): new or empty, or this "
                                   "run's (its run.key) with --resume; not inside --out",
                        .fronts = FrontEnds::cli}},
      {&R::resume, {.name = "resume", .meaning = "Finish the run of --checkpoint, computing only the unfinished chunks",
                    .fronts = FrontEnds::cli}},
      {&R::plane, {.name = "plane", .meaning = "The two states of the basin picture, A,B (default: the first two boxed)",
                   .fronts = FrontEnds::cli}},
      {&R::no_figures, {.name = "no_figures", .meaning = "Write data only (no matplotlib)", .fronts = FrontEnds::cli}},
  };
  return t;
}

namespace {

// A text as messages echo it: quoted when empty or with blanks.
std::string echo(const std::string& text) {
  if (!text.empty() && text.find_first_of(" \t") == std::string::npos) return text;
  return "'" + text + "'";
}

double number(const std::string& text, const std::string& what) {
  const ParsedNumber v = parse_number(text);
  if (v.status != ParsedNumber::Status::ok || !std::isfinite(v.value))
    fail<R>({{"box", ""}}, fmt::format("{} {} is not a finite number (allowed: a finite number)", what, echo(text)));
  return v.value;
}

// "NAME:LO:HI", the state checked against the model.
BasinBox parse_box(const std::string& text, const ModelInfo& model) {
  const auto a = text.find(':'), b = text.rfind(':');
  if (a == std::string::npos || a == b)
    fail<R>({{"box", "'" + text + "'"}}, "is not NAME:LO:HI (e.g. y:0:0.002)");
  const std::string name = text.substr(0, a);
  BasinBox box{name, number(text.substr(a + 1, b - a - 1), name + " LO"), number(text.substr(b + 1), name + " HI")};
  try {
    model.state_index(name);
  } catch (const InputError& e) {
    fail<R>({{"box", ""}}, fmt::format("{}: {}", name, e.what()));
  }
  return box;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
  while (!s.empty() && s.front() == ' ') s.erase(0, 1);
  return s;
}

// One column per state name (any order; others are refused), one row per sample; a state without
// a column starts at the model's initial state (as an unboxed state does), not at 0. Errors in
// the file name its line (FILE:LINE).
std::vector<Eigen::VectorXd> read_initial_states(const std::string& file, const Parameters& p) {
  const ModelInfo& model = p.model().info();
  const Eigen::VectorXd initial = paper_initial_state(p);
  std::ifstream in(file);
  if (!in) fail<R>({{"initial_states_file", file}}, ": cannot be read (does it exist?)");
  std::string line;
  if (!std::getline(in, line))
    throw InputError(fmt::format("{}:1: empty file (allowed: a header of state names, then rows)", file));
  std::vector<int> col_state;
  std::vector<bool> seen(std::size_t(model.dim()), false);
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) {
    name = trimmed(name);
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
  std::vector<Eigen::VectorXd> out;
  for (int lineno = 2; std::getline(in, line); ++lineno) {
    if (line.empty() || line == "\r") continue;
    std::stringstream ss(line);
    Eigen::VectorXd w = initial;
    std::size_t c = 0;
    for (std::string cell; std::getline(ss, cell, ','); ++c) {
      if (c >= col_state.size())
        throw InputError(fmt::format("{}:{}: more values than the {} columns of the header", file, lineno,
                                     col_state.size()));
      cell = trimmed(cell);
      const ParsedNumber v = parse_number(cell);
      if (v.status != ParsedNumber::Status::ok || !std::isfinite(v.value))
        throw InputError(fmt::format("{}:{}: column {} {} is not a finite number (allowed: a finite number)",
                                     file, lineno, c + 1, echo(cell)));
      w[col_state[c]] = v.value;
    }
    if (c != col_state.size())
      throw InputError(fmt::format("{}:{}: {} values (allowed: {}, one per column of the header)", file, lineno, c,
                                   col_state.size()));
    out.push_back(w);
  }
  if (out.empty()) throw InputError(fmt::format("{}: no rows (allowed: at least one initial state)", file));
  return out;
}

}  // namespace

BasinOptions BasinRequest::validate(const Parameters& p) const {
  const ModelInfo& model = p.model().info();
  BasinOptions o;
  if (seed < 0) fail<R>({{"seed", fmt::format("{}", seed)}}, "is out of range (allowed: an integer >= 0)");
  o.samples = samples;
  o.seed = static_cast<std::uint64_t>(seed);
  for (const std::string& b : box) o.boxes.push_back(parse_box(b, model));
  o.initial_states = initial_states_file.empty() ? initial_states : read_initial_states(initial_states_file, p);
  for (std::size_t i = 0; i < initial_states.size(); ++i)
    if (initial_states[i].size() != model.dim())
      fail<R>({{"initial_states", ""}},
              fmt::format("row {} has {} values (allowed: {}, the states of {})", i + 1, initial_states[i].size(),
                          model.dim(), model.name));
  if (!o.initial_states.empty() && !o.boxes.empty())
    fail<R>({}, "`box` and `initial_states` exclude each other (give one)");
  if (o.initial_states.empty() && o.boxes.empty()) {
    std::string states;
    for (const StateInfo& st : model.states) states += (states.empty() ? "" : ", ") + st.name;
    fail<R>({}, fmt::format("basin stability needs a box for at least one state (`box` NAME:LO:HI; states: {})",
                            states));
  }
  if (o.initial_states.empty() && (samples < 1 || samples > 100'000'000))
    fail<R>({{"samples", fmt::format("{}", samples)}}, "is out of range (allowed: an integer from 1 to 100000000)");
  if (param) {
    if (!from || !to) fail<R>({{"param", ""}}, "needs `from` and `to` (and `n`, default 11)");
    if (n < 1 || n > 100'000)
      fail<R>({{"n", fmt::format("{}", n)}}, "is out of range (allowed: an integer from 1 to 100000)");
    o.param = *param;
    o.from = *from;
    o.to = *to;
    o.n = n;
  }
  if (!(std::isfinite(t_end) && t_end > 0))
    fail<R>({{"t_end", value_text(t_end)}}, "is out of range (allowed: finite, > 0)");
  if (!(rtol >= 1e-14 && rtol <= 1e-2))
    fail<R>({{"rtol", value_text(rtol)}}, "is out of range (allowed: 1e-14 <= `=rtol` <= 1e-2)");
  if (!(match_tol > 0 && match_tol < 0.1))
    fail<R>({{"match_tol", value_text(match_tol)}}, "is out of range (allowed: 0 < `=match_tol` < 0.1)");
  if (chunk < 1 || chunk > 1'000'000)
    fail<R>({{"chunk", fmt::format("{}", chunk)}}, "is out of range (allowed: an integer from 1 to 1000000)");
  if (threads < 0 || threads > 1024)
    fail<R>({{"threads", fmt::format("{}", threads)}}, "is out of range (allowed: an integer from 0 to 1024)");
  o.t_end = t_end;
  o.integrate.rtol = rtol;
  o.integrate.method = as_fields<R>([&] { return method_from_name(method); });
  o.match_tol = match_tol;
  o.chunk = chunk;
  o.threads = thread_count(threads);
  return o;
}

BasinPlan BasinRequest::plan(const Parameters& p, const BasinOptions& o) const {
  return as_fields<R>([&] { return BasinPlan(p, o); });
}

std::array<int, 2> BasinRequest::plane_states(const ModelInfo& model) const {
  std::array<int, 2> states = {-1, -1};
  if (!plane.empty()) {
    const auto c = plane.find(',');
    if (c == std::string::npos) fail<R>({{"plane", "'" + plane + "'"}}, "is not A,B (two state names)");
    as_fields<R>([&] {
      states[0] = model.state_index(plane.substr(0, c));
      states[1] = model.state_index(plane.substr(c + 1));
    });
    return states;
  }
  std::vector<std::string> boxed;
  for (const std::string& b : box) boxed.push_back(b.substr(0, b.find(':')));
  for (std::size_t b = 0; b < boxed.size() && b < 2; ++b) states[b] = model.state_index(boxed[b]);
  if (states[1] < 0) {
    states[0] = 0;
    states[1] = model.dim() > 1 ? 1 : 0;
    if (states[0] == states[1] && states[0] >= 0 && !boxed.empty()) states[0] = model.state_index(boxed[0]);
  }
  return states;
}

}  // namespace stickslip
