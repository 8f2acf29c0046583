// Tests of the interval condensation of the collocation system (bifurcation/collocation.hpp,
// condense_interval and condense_rhs): on random blocks of the shapes the cycle branches use
// (3 states at m = 4: 12 x 9 interior and 12 x 8 outer columns; 2 states: 8 x 6 and 8 x 6) and of
// a run-time-sized shape (15 x 12, 15 x 8), against two oracles: the unknowns of a system built
// from chosen ones (dI = top - E dO and B dO = tail, the condensation's defining identities), and
// Eigen's run-time-sized HouseholderQR applied as the condensation did before the fixed-size
// shapes existed (the fixed-size path must give the same bits).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "stickslip/bifurcation/collocation.hpp"

namespace stickslip {
namespace {

struct Shape {
  int rows, interior, outer;
};

class Condensation : public ::testing::TestWithParam<Shape> {};

TEST_P(Condensation, RecoversTheUnknownsOfASystemBuiltFromThem) {
  const Shape s = GetParam();
  std::mt19937 rng(12345);
  std::normal_distribution<double> nd;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd ci(s.rows, s.interior), co(s.rows, s.outer);
    for (Eigen::Index i = 0; i < ci.size(); ++i) ci.data()[i] = nd(rng);
    for (Eigen::Index i = 0; i < co.size(); ++i) co.data()[i] = nd(rng);
    Eigen::VectorXd di(s.interior), d_o(s.outer);
    for (Eigen::Index i = 0; i < di.size(); ++i) di(i) = nd(rng);
    for (Eigen::Index i = 0; i < d_o.size(); ++i) d_o(i) = nd(rng);
    const Eigen::VectorXd r = ci * di + co * d_o;
    IntervalQR qr;
    Eigen::MatrixXd elim, reduced, scratch;
    condense_interval(ci, co, qr, elim, reduced, scratch);
    Eigen::VectorXd top, tail, vscratch;
    condense_rhs(qr, r, top, tail, vscratch);
    ASSERT_EQ(elim.rows(), s.interior);
    ASSERT_EQ(reduced.rows(), s.rows - s.interior);
    // Well-conditioned random blocks: the identities hold to a few hundred ulps.
    EXPECT_LT((top - elim * d_o - di).lpNorm<Eigen::Infinity>(), 1e-11) << "trial " << trial;
    EXPECT_LT((reduced * d_o - tail).lpNorm<Eigen::Infinity>(), 1e-11) << "trial " << trial;
  }
}

TEST_P(Condensation, GivesTheBitsOfEigensRunTimeSizedHouseholderQR) {
  const Shape s = GetParam();
  std::mt19937 rng(777);
  std::uniform_real_distribution<double> ud(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd ci(s.rows, s.interior), co(s.rows, s.outer);
    for (Eigen::Index i = 0; i < ci.size(); ++i) ci.data()[i] = ud(rng);
    for (Eigen::Index i = 0; i < co.size(); ++i) co.data()[i] = ud(rng);
    Eigen::VectorXd r(s.rows);
    for (Eigen::Index i = 0; i < r.size(); ++i) r(i) = ud(rng);
    // The reference: the condensation as written on run-time-sized matrices.
    const Eigen::HouseholderQR<Eigen::MatrixXd> ref(ci);
    Eigen::MatrixXd q = co;
    q.applyOnTheLeft(ref.householderQ().transpose());
    Eigen::MatrixXd want_elim = q.topRows(s.interior);
    ref.matrixQR().topLeftCorner(s.interior, s.interior).triangularView<Eigen::Upper>().solveInPlace(want_elim);
    const Eigen::MatrixXd want_reduced = q.bottomRows(s.rows - s.interior);
    Eigen::VectorXd qr_r = r;
    qr_r.applyOnTheLeft(ref.householderQ().transpose());
    Eigen::VectorXd want_top = qr_r.head(s.interior);
    ref.matrixQR().topLeftCorner(s.interior, s.interior).triangularView<Eigen::Upper>().solveInPlace(want_top);
    const Eigen::VectorXd want_tail = qr_r.tail(s.rows - s.interior);

    IntervalQR qr;
    Eigen::MatrixXd elim, reduced, scratch;
    condense_interval(ci, co, qr, elim, reduced, scratch);
    Eigen::VectorXd top, tail, vscratch;
    condense_rhs(qr, r, top, tail, vscratch);
    EXPECT_EQ((elim - want_elim).cwiseAbs().maxCoeff(), 0.0) << "trial " << trial;
    EXPECT_EQ((reduced - want_reduced).cwiseAbs().maxCoeff(), 0.0) << "trial " << trial;
    EXPECT_EQ((top - want_top).cwiseAbs().maxCoeff(), 0.0) << "trial " << trial;
    EXPECT_EQ((tail - want_tail).cwiseAbs().maxCoeff(), 0.0) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, Condensation,
                         ::testing::Values(Shape{12, 9, 8}, Shape{8, 6, 6}, Shape{15, 12, 8}),
                         [](const ::testing::TestParamInfo<Shape>& shape) {
                           return std::to_string(shape.param.rows) + "x" +
                                  std::to_string(shape.param.interior) + "x" +
                                  std::to_string(shape.param.outer);
                         });

}  // namespace
}  // namespace stickslip
