// The requests of the commands (include/stickslip/requests/): their field tables against the
// CLI's options (the subcommands as main() builds them, walked option by option), and the
// spelling of their errors for each front end.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "commands.hpp"
#include "input_error.hpp"
#include "stickslip/requests/analyze.hpp"
#include "stickslip/requests/basin.hpp"
#include "stickslip/requests/chart.hpp"
#include "stickslip/requests/cycle_curve.hpp"
#include "stickslip/requests/cycles.hpp"
#include "stickslip/requests/eigen.hpp"
#include "stickslip/requests/hopf.hpp"
#include "stickslip/requests/hopf_curve.hpp"
#include "stickslip/requests/simulate.hpp"
#include "stickslip/requests/sweep.hpp"

namespace stickslip {
namespace {

using testing_input::error_of;

// The commands whose options come from a request, with its fields.
const std::map<std::string, std::vector<FieldInfo>>& request_tables() {
  static const std::map<std::string, std::vector<FieldInfo>> t = {
      {"analyze", field_infos<AnalyzeRequest>()},   {"hopf", field_infos<HopfRequest>()},
      {"hopf-curve", field_infos<HopfCurveRequest>()}, {"chart", field_infos<ChartRequest>()},
      {"eigen", field_infos<EigenRequest>()},       {"simulate", field_infos<SimulateRequest>()},
      {"sweep", field_infos<SweepRequest>()},       {"cycles", field_infos<CyclesRequest>()},
      {"basin", field_infos<BasinRequest>()},       {"map", field_infos<MapRequest>()},
      {"cycle-curve", field_infos<CycleCurveRequest>()},
  };
  return t;
}

// Options of every subcommand that are not settings of a computation (add_common_options).
const std::set<std::string> common_options = {"--help", "--model", "--model-option", "--config",
                                              "--set", "--out", "--json", "--quiet"};

// Commands without settings of a computation of their own: models lists, reproduce runs the
// paper's figures from their fixed settings.
const std::set<std::string> not_on_requests = {"models", "reproduce"};

// The fields that only one front end takes (FrontEnds::cli, FrontEnds::python), and why: a
// checkpoint folder to resume from, an MPI job and the figures are the CLI's (Python runs a plan
// on threads in one call and draws nothing), basin's plane picks the states of its figure, and
// basin's initial states are a CSV file on the command line and an array in Python. Every other
// field is an option and a keyword argument both.
const std::map<std::string, std::set<std::string>> cli_only = {
    {"basin", {"initial_states_file", "checkpoint", "resume", "plane", "no_figures"}},
    {"map", {"checkpoint", "resume", "no_figures"}},
    {"cycles", {"no_figures"}},
    {"cycle-curve", {"no_figures"}},
    {"chart", {"cycles", "cycles_ntst", "map_dir"}},
};
const std::map<std::string, std::set<std::string>> python_only = {{"basin", {"initial_states"}}};

std::set<std::string> cli_options(const CLI::App& sub) {
  std::set<std::string> out;
  for (const CLI::Option* o : sub.get_options())
    if (!common_options.count(o->get_name())) out.insert(o->get_name());
  return out;
}

TEST(Requests, EveryCommandsCliOptionsAreItsRequestsFields) {
  CLI::App app;
  for (auto setup : cli::registered_commands()) setup(app);
  std::set<std::string> seen;
  for (const CLI::App* sub : app.get_subcommands({})) {
    const std::string name = sub->get_name();
    seen.insert(name);
    const auto table = request_tables().find(name);
    if (table == request_tables().end()) {
      EXPECT_TRUE(not_on_requests.count(name)) << name << " has no request";
      continue;
    }
    std::set<std::string> fields;
    for (const FieldInfo& f : table->second) {
      if (!f.on_cli()) continue;
      EXPECT_TRUE(fields.insert(f.flag()).second) << name << ": " << f.flag() << " twice";
      if (!f.cli_second.empty()) fields.insert(f.cli_second);
    }
    EXPECT_EQ(cli_options(*sub), fields) << name;
    // A meaning that names other fields names them as flags here (spell_names).
    for (const CLI::Option* o : sub->get_options()) {
      if (common_options.count(o->get_name())) continue;
      EXPECT_EQ(o->get_description().find('`'), std::string::npos) << name << " " << o->get_name();
    }
  }
  for (const auto& [name, fields] : request_tables()) EXPECT_TRUE(seen.count(name)) << name;
}

TEST(Requests, OnlyTheListedFieldsBelongToOneFrontEnd) {
  for (const auto& [command, fields] : request_tables()) {
    std::set<std::string> cli, python;
    for (const FieldInfo& f : fields) {
      if (!f.on_python()) cli.insert(f.name);
      if (!f.on_cli()) python.insert(f.name);
    }
    const auto c = cli_only.find(command);
    const auto p = python_only.find(command);
    EXPECT_EQ(cli, c == cli_only.end() ? std::set<std::string>{} : c->second) << command;
    EXPECT_EQ(python, p == python_only.end() ? std::set<std::string>{} : p->second) << command;
  }
}

TEST(Requests, AMeaningNamesOtherFieldsAsEachFrontEndSpellsThem) {
  // basin's param: "with `from`, `to`, `n`" in the table.
  const auto meaning = [](Spelling how) {
    for (const FieldInfo& f : field_infos<BasinRequest>(how))
      if (f.name == "param") return f.meaning;
    return std::string();
  };
  EXPECT_EQ(meaning(Spelling::cli), "Parameter of a study (with --from, --to, --n)");
  EXPECT_EQ(meaning(Spelling::python), "Parameter of a study (with start, stop, n)");
}

TEST(Requests, FieldNamesAreUniqueSnakeCaseWithAMeaning) {
  for (const auto& [command, fields] : request_tables()) {
    std::set<std::string> names, keywords;
    for (const FieldInfo& f : fields) {
      EXPECT_TRUE(names.insert(f.name).second) << command << ": " << f.name;
      if (f.on_python()) {
        EXPECT_TRUE(keywords.insert(f.keyword()).second) << command << ": " << f.keyword();
      }
      EXPECT_FALSE(f.meaning.empty()) << command << ": " << f.name;
      EXPECT_EQ(f.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_"), std::string::npos)
          << command << ": " << f.name;
    }
  }
}

TEST(Requests, AnErrorIsSpelledWithEachFrontEndsNames) {
  const Parameters p;
  try {
    SimulateRequest r;
    r.output_step = 1e-6;
    r.validate(p);
    FAIL() << "no error";
  } catch (const RequestError& e) {
    const std::string cli = "--output-step 1e-06 would write 100000001 rows, more than --max-rows 1000000 "
                            "(raise --max-rows to allow it)";
    EXPECT_EQ(e.what(), cli);
    EXPECT_EQ(e.spelled(Spelling::cli), cli);
    EXPECT_EQ(e.spelled(Spelling::python),
              "output_step=1e-06 would write 100000001 rows, more than max_rows 1000000 (raise max_rows "
              "to allow it)");
  }
  try {
    SweepRequest r;
    r.to = r.from;
    r.validate(p);
    FAIL() << "no error";
  } catch (const RequestError& e) {
    // Python cannot take `from`: its arguments are start and stop.
    EXPECT_EQ(e.spelled(Spelling::cli), "--from 40 --to 40: need finite values with from != to");
    EXPECT_EQ(e.spelled(Spelling::python), "start=40, stop=40: need finite values with start != stop");
  }
  // A pair given as two options on the command line, one argument in Python.
  HopfCurveRequest curve;
  curve.seed = {300, 1.75e-3};
  try {
    curve.validate();
    FAIL() << "no error";
  } catch (const RequestError& e) {
    EXPECT_EQ(e.spelled(Spelling::cli),
              "--seed-x 300 --seed-y 0.00175: the seed must lie in the window [0, 200] x [0.001, 0.003]");
    EXPECT_EQ(e.spelled(Spelling::python),
              "seed=(300, 0.00175): the seed must lie in the window [0, 200] x [0.001, 0.003]");
  }
  // A check of the library that names the option (a range of the chart) is about that field.
  ChartRequest chart;
  chart.nx = chart.ny = 3;
  chart.x_range = {10, 5};
  try {
    chart.run(p);
    FAIL() << "no error";
  } catch (const RequestError& e) {
    EXPECT_EQ(e.spelled(Spelling::cli), "--x-range for sigma2: 10:5 is empty or inverted (allowed: A < B)");
    EXPECT_EQ(e.spelled(Spelling::python), "x_range for sigma2: 10:5 is empty or inverted (allowed: A < B)");
  }
}

// The checks of cycles, basin and map, once in the library: each message names the field as the
// CLI's flag and as Python's argument (the values are the ones each check refuses).
TEST(Requests, CyclesBasinAndMapChecksNameTheirFieldsForEachFrontEnd) {
  const Parameters p;
  auto spellings = [](auto&& call) -> std::pair<std::string, std::string> {
    try {
      call();
    } catch (const RequestError& e) {
      return {e.spelled(Spelling::cli), e.spelled(Spelling::python)};
    }
    return {"no error", "no error"};
  };
  CyclesRequest cyc;
  cyc.from_hopf = 86.76;
  cyc.to = 90;
  cyc.ds = 1;
  EXPECT_EQ(spellings([&] { cyc.validate(); }),
            std::make_pair(std::string("--ds 1 is out of range (allowed: --ds-min 1e-08 <= ds <= --ds-max 0.5)"),
                           std::string("ds=1 is out of range (allowed: ds_min 1e-08 <= ds <= ds_max 0.5)")));
  cyc.ds = 1e-2;
  cyc.to = std::nan("");
  EXPECT_EQ(spellings([&] { cyc.validate(); }),
            std::make_pair(std::string("--to must be a finite number"), std::string("to must be a finite number")));

  BasinRequest basin;
  basin.param = "sigma2";
  basin.box = {"y:0:0.002"};
  EXPECT_EQ(spellings([&] { basin.validate(p); }),
            std::make_pair(std::string("--param needs --from and --to (and --n, default 11)"),
                           std::string("param needs start and stop (and n, default 11)")));
  basin.param.reset();
  basin.initial_states = {Eigen::Vector3d(0.01, 0.002, 0)};
  EXPECT_EQ(spellings([&] { basin.validate(p); }),
            std::make_pair(std::string("--box and --initial-states exclude each other (give one)"),
                           std::string("box and initial_states exclude each other (give one)")));
  basin.initial_states.clear();
  basin.box = {"q:0:1"};
  EXPECT_EQ(spellings([&] { basin.validate(p); }).first,
            "--box q: model belt has no state 'q' (its states: x, y, z)");
  basin.box = {"y:0:0.002"};
  basin.match_tol = 0.5;
  EXPECT_EQ(spellings([&] { basin.validate(p); }).second,
            "match_tol=0.5 is out of range (allowed: 0 < match_tol < 0.1)");

  MapRequest map;
  map.y = "sigma2";
  EXPECT_EQ(spellings([&] { map.validate(p); }),
            std::make_pair(std::string("--x and --y name the same parameter (sigma2)"),
                           std::string("x and y name the same parameter (sigma2)")));
  map.y = "vb";
  map.continue_from_neighbour = true;
  map.x_range = {10, 5};
  map.nx = map.ny = 2;
  EXPECT_EQ(spellings([&] { map.plan(p, map.validate(p)); }),
            std::make_pair(std::string("--x-range for sigma2: 10:5 is empty or inverted (allowed: A < B)"),
                           std::string("x_range for sigma2: 10:5 is empty or inverted (allowed: A < B)")));
}

}  // namespace
}  // namespace stickslip
