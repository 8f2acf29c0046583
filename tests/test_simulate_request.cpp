// The checked requests of simulate and sweep (requests/simulate.hpp, requests/sweep.hpp), shared by the CLI
// and Python: defaults, section texts, and the messages of bad input (option, value, range).
#include <gtest/gtest.h>

#include "input_error.hpp"

#include <cmath>

#include "stickslip/requests/simulate.hpp"
#include "stickslip/requests/sweep.hpp"

namespace stickslip {
namespace {

using testing_input::error_of;

TEST(SimulateRequest, DefaultsAreThePapersInitialStateAndTheCliDefaults) {
  const Parameters p;  // Table 1, vb = 1.75e-3
  const SimulateSetup s = SimulateRequest{}.validate(p);
  // docs/model.md: x0 = 0.01 m, y0 = v_b, z0 = 1.1e-5 m.
  EXPECT_EQ(s.w0[0], 0.01);
  EXPECT_EQ(s.w0[1], 1.75e-3);
  EXPECT_EQ(s.w0[2], 1.1e-5);
  EXPECT_EQ(s.t_end, 100.0);
  EXPECT_EQ(s.integrate.rtol, 1e-8);
  EXPECT_EQ(s.integrate.output, OutputMode::every_step);
  EXPECT_DOUBLE_EQ(s.stick_threshold, 1.75e-5);  // 1e-2 |v_b|
  EXPECT_EQ(s.user_sections, 0);
  EXPECT_FALSE(s.attractor.stop_when_converged);
}

TEST(SimulateRequest, SectionsAreParsedOrRejectedWithTheirText) {
  const ModelInfo& model = Parameters().model().info();  // the belt's states x, y, z
  auto parse_section = [&](const std::string& text) { return stickslip::parse_section(text, model); };
  const Section a = parse_section("x:0.012:+1");
  EXPECT_EQ(a.component, 0);
  EXPECT_EQ(a.value, 0.012);
  EXPECT_EQ(a.direction, 1);
  const Section b = parse_section("z:-1e-6:0");
  EXPECT_EQ(b.component, 2);
  EXPECT_EQ(b.direction, 0);
  EXPECT_EQ(parse_section("y:0:-1").direction, -1);
  for (const char* bad : {"x:1", "w:0:1", "x:abc:1", "x:nan:1", "x:1:2", "x::1"})
    EXPECT_NE(error_of([&] { parse_section(bad); }).find(std::string("--section '") + bad + "'"),
              std::string::npos)
        << bad;
  SimulateRequest r;
  r.sections = {"x:0.012:+1", "y:0:-1"};
  EXPECT_EQ(r.validate(Parameters()).user_sections, 2);
}

TEST(SimulateRequest, BadValuesNameTheOptionValueAndRange) {
  const Parameters p;
  auto sim = [&](auto change) {
    SimulateRequest r;
    change(r);
    return error_of([&] { r.validate(p); });
  };
  EXPECT_EQ(sim([](SimulateRequest& r) { r.rtol = 1; }),
            "--rtol 1 is out of range (allowed: 1e-14 <= rtol <= 1e-2)");
  EXPECT_EQ(sim([](SimulateRequest& r) { r.t_end = -5; }),
            "--t-end -5 is out of range (allowed: finite, > 0)");
  EXPECT_EQ(sim([](SimulateRequest& r) { r.x0 = NAN; }), "--x0 nan is not finite");
  EXPECT_NE(sim([](SimulateRequest& r) { r.output_step = 1e-6; }).find("raise --max-rows"),
            std::string::npos);
  auto swp = [&](auto change) {
    SweepRequest r;
    change(r);
    return error_of([&] { r.validate(p); });
  };
  EXPECT_EQ(swp([](SweepRequest& r) { r.n = 1; }), "--n 1 is out of range (allowed: >= 2)");
  EXPECT_EQ(swp([](SweepRequest& r) { r.threads = 3; }), "--threads 3 is out of range (allowed: 1, 2)");
  EXPECT_EQ(swp([](SweepRequest& r) { r.to = 40; }), "--from 40 --to 40: need finite values with from != to");
  EXPECT_NE(swp([](SweepRequest& r) { r.param = "sigma3"; }).find("sigma3"), std::string::npos);
  const SweepOptions so = SweepRequest{}.validate(p);
  EXPECT_EQ(so.param, "sigma2");
  EXPECT_EQ(so.n, 200u);
  EXPECT_TRUE(so.attractor.stop_when_converged);
  EXPECT_FALSE(so.w0.has_value());  // the sweep's own default start
}

}  // namespace
}  // namespace stickslip
