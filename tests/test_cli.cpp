// The stickslip command-line tool (built binary STICKSLIP_CLI): JSON contracts of analyze, hopf
// and chart (docs/json.md) compared with the library and with stored answers
// (tests/data/hopf_answers.json, from the closed forms in 50-digit arithmetic by
// tests/data/make_hopf_answers.py), and every bad input: exit status 2, one line on stderr naming
// the parameter or key and its value, no file written in --out.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "stickslip/linear/analysis.hpp"
#include "subprocess.hpp"

using namespace stickslip;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct CliRun {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Cli : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          (std::string("stickslip_test_cli_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  CliRun exec(const std::string& args) { return exec(stickslip::testing_process::split_words(args)); }
  CliRun exec(const std::vector<std::string>& args) {
    std::vector<std::string> argv{STICKSLIP_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto p = stickslip::testing_process::run_process(argv);
    return {p.status, p.out, p.err};
  }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    return p;
  }
  // A bad input: status 2, one stderr line containing every needle, nothing in --out.
  void expect_bad(const std::string& args, std::initializer_list<std::string> needles) {
    const fs::path out = dir / "out";
    fs::remove_all(out);
    const CliRun r = exec(args + " --out '" + out.string() + "'");
    EXPECT_EQ(r.status, 2) << args << "\nstderr: " << r.err;
    ASSERT_FALSE(r.err.empty()) << args;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << args << ": " << r.err;
    EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out)) << args << ": files written in --out";
    EXPECT_TRUE(r.out.empty()) << args << ": stdout " << r.out;
  }
};

void expect_rel(double got, double want, double tol, const std::string& what) {
  EXPECT_NEAR(got, want, tol * std::abs(want)) << what;
}

}  // namespace

TEST_F(Cli, AnalyzeJsonMatchesTheLibrary) {
  const CliRun r = exec("analyze --set sigma2=50 --json --out '" + (dir / "a").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"parameters", "equilibrium", "jacobian", "characteristic", "hurwitz",
                          "eigenvalues", "stable"})
    EXPECT_TRUE(j.contains(key)) << key;
  // The ten parameter names with their resolved values.
  const Parameters p = Parameters().with("sigma2", 50.0);
  ASSERT_EQ(p.size(), 10u);
  ASSERT_EQ(j["parameters"].size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::string& name = p.name(i);
    ASSERT_TRUE(j["parameters"].contains(name)) << name;
  }
  const LinearAnalysis a = analyze(p);
  // Round-trip precision: the printed doubles are the library's doubles.
  EXPECT_EQ(j["equilibrium"]["x"].get<double>(), a.equilibrium[0]);
  EXPECT_EQ(j["equilibrium"]["y"].get<double>(), a.equilibrium[1]);
  EXPECT_EQ(j["equilibrium"]["z"].get<double>(), a.equilibrium[2]);
  ASSERT_EQ(j["jacobian"].size(), 3u);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(j["jacobian"][i][k].get<double>(), a.jacobian(i, k));
  ASSERT_EQ(j["characteristic"].size(), 4u);
  EXPECT_EQ(j["characteristic"][0].get<double>(), 1.0);  // leading 1 included
  for (int i = 0; i < 4; ++i) EXPECT_EQ(j["characteristic"][i].get<double>(), a.coefficients(i));
  ASSERT_EQ(j["hurwitz"].size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(j["hurwitz"][i].get<double>(), a.hurwitz(i));
  ASSERT_EQ(j["eigenvalues"].size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(j["eigenvalues"][i]["re"].get<double>(), a.eigenvalues[i].real());
    EXPECT_EQ(j["eigenvalues"][i]["im"].get<double>(), a.eigenvalues[i].imag());
  }
  EXPECT_EQ(j["stable"].get<bool>(), false);  // paper S3 (sigma2 = 50): unstable
  // Closed form (docs/model.md Eq. 12) of l0 = sigma0 k vb / (m g): an independent check of the file.
  const double g = 1 + 0.5 * std::exp(-1.75);
  expect_rel(j["characteristic"][3].get<double>(), 1e5 * 100 * 1.75e-3 / g, 1e-12, "l0");
  // --out has the tables and the summary with the same numbers.
  EXPECT_TRUE(fs::exists(dir / "a" / "summary.json"));
  EXPECT_TRUE(fs::exists(dir / "a" / "eigenvalues.csv"));
  const json s = json::parse(slurp(dir / "a" / "summary.json"));
  EXPECT_EQ(s["characteristic"], j["characteristic"]);
  // Default point (sigma2 = 0.4): the paper's Table 1 is unstable at vb = 1.75e-3 too.
  const CliRun d = exec("analyze --json");
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_EQ(json::parse(d.out)["parameters"]["sigma2"].get<double>(), 0.4);
}

TEST_F(Cli, HopfJsonMatchesStoredAnswers) {
  const json answers = json::parse(slurp(fs::path(STICKSLIP_SOURCE_DIR) / "tests/data/hopf_answers.json"));
  ASSERT_EQ(answers.size(), 2u);
  for (const auto& a : answers) {
    const std::string args = a["args"].get<std::string>();
    const CliRun r = exec(args + " --json");
    ASSERT_EQ(r.status, 0) << args << ": " << r.err;
    const json j = json::parse(r.out);
    ASSERT_TRUE(j.contains("hopf_points"));
    ASSERT_TRUE(j.contains("rejected"));
    EXPECT_TRUE(j["rejected"].empty());
    ASSERT_EQ(j["hopf_points"].size(), a["points"].size()) << args;
    for (std::size_t i = 0; i < a["points"].size(); ++i) {
      const json& got = j["hopf_points"][i];
      const json& want = a["points"][i];
      for (const char* key : {"param", "value", "omega", "transversality", "eigenvalues"})
        EXPECT_TRUE(got.contains(key)) << key;
      // Refined to ~1e-12 relative (the default --rel-tol, docs/numerics.md); omega from the eigenvalues (~1e-9: the critical
      // pair's imaginary part is well conditioned); transversality by AD vs mpmath's derivative.
      expect_rel(got["value"].get<double>(), want["value"].get<double>(), 1e-11, args + " value");
      expect_rel(got["omega"].get<double>(), want["omega"].get<double>(), 1e-8, args + " omega");
      expect_rel(got["transversality"].get<double>(), want["transversality"].get<double>(), 1e-8,
                 args + " transversality");
      EXPECT_EQ(got["eigenvalues"].size(), 3u);
    }
  }
  // A rejected zero is listed with its reason (vb = 2e-4: l2 < 0 at sigma2 ~ 3.93).
  const CliRun r = exec("hopf --param sigma2 --from 0 --to 500 --set vb=2e-4 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["rejected"].size(), 1u);
  EXPECT_NE(j["rejected"][0]["reason"].get<std::string>().find("l2 > 0"), std::string::npos);
  EXPECT_EQ(j["hopf_points"].size(), 1u);
}

TEST_F(Cli, ChartJsonHasBoundaries) {
  const CliRun r = exec("chart --x sigma2 --x-range 0:200 --y vb --y-range 0.001:0.003 --nx 41 "
                    "--ny 41 --json --quiet --out '" + (dir / "c").string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_TRUE(j.contains("boundaries"));
  ASSERT_EQ(j["boundaries"].size(), 1u);
  const json& pts = j["boundaries"][0]["points"];
  ASSERT_GT(pts.size(), 10u);
  // The paper's S2 (86.76, 1.75e-3) lies on the curve: some segment brackets it in sigma2 with
  // vb within 2e-6 (paper Sec. 4.2; 4 digits).
  bool found = false;
  for (std::size_t k = 1; k < pts.size(); ++k) {
    const double x0 = pts[k - 1][0], x1 = pts[k][0];
    if ((x0 - 86.76) * (x1 - 86.76) <= 0 && x0 != x1) {
      const double y = pts[k - 1][1].get<double>() +
                       (pts[k][1].get<double>() - pts[k - 1][1].get<double>()) * (86.76 - x0) / (x1 - x0);
      EXPECT_NEAR(y, 1.75e-3, 2e-6);
      found = true;
    }
  }
  EXPECT_TRUE(found);
  EXPECT_TRUE(fs::exists(dir / "c" / "region_map.csv"));
  EXPECT_TRUE(fs::exists(dir / "c" / "boundaries.csv"));
  // --log-x works and also finds the branch.
  const CliRun l = exec("chart --x sigma2 --x-range 10:200 --log-x --y vb --y-range 0.001:0.003 "
                    "--nx 31 --ny 31 --json --quiet");
  ASSERT_EQ(l.status, 0) << l.err;
  EXPECT_EQ(json::parse(l.out)["boundaries"].size(), 1u);
}

TEST_F(Cli, BadInputExitsWith2OneLineNoFiles) {
  // Parameters out of their ranges (parameters.hpp)
  expect_bad("analyze --set m=0", {"m", "0"});
  expect_bad("analyze --set Fs=0.5", {"Fs", "0.5"});
  expect_bad("analyze --set vs=0", {"vs", "0"});
  expect_bad("analyze --set vs=-1e-3", {"vs", "-0.001"});
  expect_bad("analyze --set k=-5", {"k", "-5"});
  expect_bad("analyze --set sigma1=-1", {"sigma1", "-1"});
  expect_bad("analyze --set sigma2=nan", {"sigma2", "nan"});
  // vb = 0: no isolated sliding equilibrium (the message says why). vb < 0 is not bad input: it
  // has the mirror image of the sliding equilibrium (z_e = -g(|vb|)/sigma0), checked below
  // against the library.
  expect_bad("analyze --set vb=0", {"vb", "0", "no isolated sliding equilibrium"});
  {
    const CliRun mirror = exec("analyze --set vb=-0.001 --json");
    ASSERT_EQ(mirror.status, 0) << mirror.err;
    const json jm = json::parse(mirror.out);
    const LinearAnalysis am = analyze(Parameters().with("vb", -0.001));
    EXPECT_EQ(jm["equilibrium"]["x"].get<double>(), am.equilibrium[0]);
    EXPECT_EQ(jm["equilibrium"]["z"].get<double>(), am.equilibrium[2]);
    const double g = 1 + 0.5 * std::exp(-1.0);  // g(|vb|), |vb| / vs = 1
    expect_rel(jm["equilibrium"]["z"].get<double>(), -g / 1e5, 1e-15, "mirror z_e");
  }
  expect_bad("analyze --set sigma9=1", {"sigma9"});
  expect_bad("analyze --set sigma2", {"sigma2"});
  expect_bad("hopf --param sigma9 --from 0 --to 1", {"sigma9"});
  // Config files: unknown key, malformed TOML (file:line), bad value (file:line)
  const fs::path unknown = write("unknown.toml", "[parameters]\nsigma2 = 1\nmu = 3\n");
  expect_bad("analyze --config '" + unknown.string() + "'", {unknown.string() + ":3", "mu"});
  const fs::path malformed = write("malformed.toml", "[parameters]\nsigma2 = [1,\n");
  expect_bad("analyze --config '" + malformed.string() + "'", {malformed.string() + ":"});
  const fs::path badval = write("badval.toml", "[parameters]\nm = 0\n");
  expect_bad("analyze --config '" + badval.string() + "'", {badval.string() + ":2", "m = 0"});
  expect_bad("analyze --config '" + (dir / "missing.toml").string() + "'", {"missing.toml"});
  // Ranges: empty, inverted, log with A <= 0, vb = 0 at an end (no isolated equilibrium; vb < 0
  // has the mirror one, so a range -1e-3:1e-3 across 0 is not rejected), malformed
  expect_bad("hopf --param sigma2 --from 5 --to 5", {"sigma2", "5"});
  expect_bad("hopf --param sigma2 --from 10 --to 5", {"sigma2", "10", "5"});
  expect_bad("hopf --param sigma2 --from 0 --to 5 --log", {"sigma2", "0"});
  expect_bad("hopf --param vb --from -1e-3 --to 0", {"vb", "vb = 0"});
  expect_bad("chart --x-range 200:0 --nx 5 --ny 5", {"--x-range", "200"});
  expect_bad("chart --y-range 0:0.003 --nx 5 --ny 5", {"vb", "0"});
  expect_bad("chart --x-range 1:2:3 --nx 5 --ny 5", {"--x-range", "1:2:3"});
  expect_bad("chart --x vb --y vb --nx 5 --ny 5", {"vb"});
  expect_bad("chart --x sigma2 --x-range 0:200 --log-x --nx 5 --ny 5", {"sigma2", "0"});
}

TEST_F(Cli, UnitsArePrintedOnlyWhereTheModelHasThem) {
  // docs/cli.md, "Units": the built-in belt is in SI; the nondimensional Thomsen-Fidlin model file
  // (states of unit "1", parameters without units) prints none, in CSV headers and in the text.
  const std::string file = std::string(STICKSLIP_SOURCE_DIR) + "/configs/models/thomsen_fidlin2003.toml";
  auto first_line = [](const fs::path& p) {
    const std::string s = slurp(p);
    return s.substr(0, s.find('\n'));
  };
  // The belt: the paper's Hopf point in sigma2.
  CliRun r = exec({"hopf", "--param", "sigma2", "--from", "80", "--to", "90", "--out", (dir / "hb").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(first_line(dir / "hb" / "hopf_points.csv"), "sigma2 [N*s/m],omega [rad/s],transversality,hopf");
  EXPECT_NE(r.out.find(" rad/s, dDelta/dsigma2"), std::string::npos) << r.out;
  r = exec({"simulate", "--t-end", "2", "--out", (dir / "sb").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(first_line(dir / "sb" / "timeseries.csv"), "t [s],x [m],y [m/s],z [m],v_r [m/s],friction_force [N],stick");
  EXPECT_NE(r.out.find("at t = 2 s\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final state: x = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" m/s, z = "), std::string::npos) << r.out;
  // The file: its Hopf point in vb (0.44096, the file's comment).
  r = exec({"hopf", "--model", file, "--param", "vb", "--from", "0.2", "--to", "0.5", "--out", (dir / "hf").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(first_line(dir / "hf" / "hopf_points.csv"), "vb,omega,transversality,hopf");
  EXPECT_NE(r.out.find("Hopf point: vb = 0.4409"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("rad/s"), std::string::npos) << r.out;
  r = exec({"analyze", "--model", file, "--out", (dir / "af").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(first_line(dir / "af" / "eigenvalues.csv"), "re,im");
  r = exec({"simulate", "--model", file, "--t-end", "2", "--out", (dir / "sf").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string header = first_line(dir / "sf" / "timeseries.csv");
  EXPECT_EQ(header.rfind("t,x,y", 0), 0u) << header;
  EXPECT_EQ(header.find('['), std::string::npos) << header;
  EXPECT_NE(r.out.find("at t = 2\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final state: x = "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find(" 1,"), std::string::npos) << "no unit \"1\" after a number: " << r.out;
}
