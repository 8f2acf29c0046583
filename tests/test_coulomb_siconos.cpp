// A two-block chain with Coulomb friction (friction=coulomb, static level = kinetic level Fc,
// v_s = 0, viscous sigma2) against Siconos, the reference simulator of nonsmooth mechanics
// (Debian's python3-siconos): tests/siconos_chain.py simulates the same system as a first-order
// linear system with a relay by Moreau-Jean time stepping (theta = 0.5). Its references at h =
// 1e-4 and 1e-5 are kept in tests/data (the commands are in the script); its error is O(h^2)
// between the events, so the finer run lies ~100 times closer to the event-located solution
// than the coarser one, which is the evidence that both describe the same trajectory.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "subprocess.hpp"
#include "stickslip/integrate/attractor.hpp"
#include "stickslip/integrate/integrator.hpp"
#include "stickslip/model/registry.hpp"

using namespace stickslip;

namespace {

// Rows t, x1, y1, x2, y2 (the script's output; '#' starts the header line).
std::vector<std::array<double, 5>> read_rows(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<std::array<double, 5>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::array<double, 5> r{};
    std::stringstream ss(line);
    for (double& v : r) {
      std::string cell;
      std::getline(ss, cell, ',');
      v = std::stod(cell);
    }
    rows.push_back(r);
  }
  return rows;
}

std::string data(const std::string& name) {
  // Appended in place: GCC 12 at -O1 warns (a false -Warray-bounds) on string + literal + string.
  std::string path(STICKSLIP_SOURCE_DIR);
  path += "/tests/data/";
  path += name;
  return path;
}

// Our solution on the script's grid (every 0.01 s to 4 s): the script's system and start.
IntegrationResult ours() {
  const Model m = make_model("belt_chain", {{"blocks", "2"}, {"friction", "coulomb"}});
  const Parameters p = m.defaults().with("vs", 0.0).with("Fs", 1.0).with("Fc", 1.0);
  Eigen::VectorXd w0 = paper_initial_state(p);
  w0[2] = 0.008;
  IntegrateOptions o;
  o.rtol = 1e-11;
  o.output = OutputMode::uniform;
  o.output_step = 0.01;
  return integrate(p, w0, 0.0, 4.0, o);
}

// max over the common rows of |x_ours - x_ref| (both displacements).
double max_x_error(const IntegrationResult& r, const std::vector<std::array<double, 5>>& ref) {
  double e = 0.0;
  for (std::size_t k = 0; k < std::min(ref.size(), r.samples.size()); ++k) {
    EXPECT_NEAR(ref[k][0], r.samples.t[k], 1e-9);
    e = std::max({e, std::abs(ref[k][1] - r.samples.component(k, 0)),
                  std::abs(ref[k][3] - r.samples.component(k, 2))});
  }
  return e;
}

}  // namespace

TEST(CoulombSiconos, TwoBlockChainMatchesSiconosAsItsStepShrinks) {
  const IntegrationResult r = ours();
  ASSERT_TRUE(r.ok()) << r.message;
  // Both contacts change mode in this run (block 2 breaks loose too).
  bool moved[2] = {false, false};
  for (const ModeTransition& t : r.transitions) moved[t.contact] = true;
  EXPECT_TRUE(moved[0] && moved[1]);
  const auto coarse = read_rows(data("siconos_chain_h1e-4.csv"));
  const auto fine = read_rows(data("siconos_chain_h1e-5.csv"));
  ASSERT_EQ(coarse.size(), 401u);
  ASSERT_EQ(fine.size(), 401u);
  const double e_coarse = max_x_error(r, coarse), e_fine = max_x_error(r, fine);
  EXPECT_LT(e_fine, 5e-11) << e_fine;     // x ~ 1e-2 m: agreement to ~1e-9 relative
  EXPECT_GT(e_coarse, 30 * e_fine) << e_coarse << " " << e_fine;  // Siconos converges to ours
}

TEST(CoulombSiconos, DebianSiconosReproducesTheStoredReference) {
  // The script run here, for the first second at the coarse step: the same numbers as the stored
  // reference (the package is the one the reference came from).
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "stickslip_siconos_chain.csv";
  const auto run = testing_process::run_process(
      {STICKSLIP_PYTHON, std::string(STICKSLIP_SOURCE_DIR) + "/tests/siconos_chain.py", "1e-4", "1",
       out.string()});
  ASSERT_EQ(run.status, 0) << run.err;
  const auto live = read_rows(out.string());
  const auto stored = read_rows(data("siconos_chain_h1e-4.csv"));
  ASSERT_EQ(live.size(), 101u);
  for (std::size_t k = 0; k < live.size(); ++k)
    for (int j = 0; j < 5; ++j) EXPECT_NEAR(live[k][std::size_t(j)], stored[k][std::size_t(j)], 1e-13) << k;
  std::filesystem::remove(out);
}
