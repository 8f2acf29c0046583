// The interval condensation of the collocation system (bifurcation/collocation.hpp:
// condense_interval, condense_rhs): a Householder QR of each interval's interior columns, with
// fixed-size paths for the shapes of 2 and 3 states at m = 4.
#include <Eigen/Dense>

#include "stickslip/bifurcation/collocation.hpp"

namespace stickslip {

namespace {

// The fixed-size condensation: R rows, I interior and O outer columns known to the compiler
// (Eigen then keeps every block on the stack). The same operations in the same order as the
// run-time-sized path below, so the same bits (tests/test_condensation.cpp). (Eigen's
// Householder loop still works on run-time-sized sub-blocks; unrolling it over fixed-size blocks
// was faster again but not to the bit: docs/decisions.md.)
template <int R, int I, int O>
void condense_fixed(const Eigen::MatrixXd& ci, const Eigen::MatrixXd& co, IntervalQR& out,
                    Eigen::MatrixXd& elim, Eigen::MatrixXd& reduced) {
  const Eigen::HouseholderQR<Eigen::Matrix<double, R, I>> qr(ci);
  Eigen::Matrix<double, R, O> s = co;
  s.applyOnTheLeft(qr.householderQ().transpose());
  Eigen::Matrix<double, I, O> e = s.template topRows<I>();
  qr.matrixQR().template topLeftCorner<I, I>().template triangularView<Eigen::Upper>().solveInPlace(e);
  out.qr = qr.matrixQR();
  out.h = qr.hCoeffs();
  elim = e;
  reduced = s.template bottomRows<R - I>();
}

template <int R, int I>
void condense_rhs_fixed(const IntervalQR& q, const Eigen::Ref<const Eigen::VectorXd>& r,
                        Eigen::VectorXd& top, Eigen::VectorXd& tail) {
  const Eigen::Map<const Eigen::Matrix<double, R, I>> qr(q.qr.data());
  const Eigen::Map<const Eigen::Matrix<double, I, 1>> h(q.h.data());
  Eigen::Matrix<double, R, 1> s = r;
  s.applyOnTheLeft(Eigen::householderSequence(qr, h).transpose());
  // The back substitution on run-time sizes, as below: Eigen's fixed-size one for 6 unknowns
  // rounds differently (1 ulp).
  top = s.template head<I>();
  q.qr.topLeftCorner(I, I).triangularView<Eigen::Upper>().solveInPlace(top);
  tail = s.template tail<R - I>();
}

}  // namespace

void condense_interval(const Eigen::MatrixXd& ci, const Eigen::MatrixXd& co, IntervalQR& qr,
                       Eigen::MatrixXd& elim, Eigen::MatrixXd& reduced, Eigen::MatrixXd& scratch) {
  const Eigen::Index rows = ci.rows(), ni = ci.cols(), no = co.cols();
  if (rows == 12 && ni == 9 && no == 8) return condense_fixed<12, 9, 8>(ci, co, qr, elim, reduced);
  if (rows == 8 && ni == 6 && no == 6) return condense_fixed<8, 6, 6>(ci, co, qr, elim, reduced);
  Eigen::HouseholderQR<Eigen::MatrixXd> h(ci);
  scratch = co;
  scratch.applyOnTheLeft(h.householderQ().transpose());
  elim = scratch.topRows(ni);
  h.matrixQR().topLeftCorner(ni, ni).triangularView<Eigen::Upper>().solveInPlace(elim);
  reduced = scratch.bottomRows(co.rows() - ni);
  qr.qr = h.matrixQR();
  qr.h = h.hCoeffs();
}

void condense_rhs(const IntervalQR& qr, const Eigen::Ref<const Eigen::VectorXd>& r,
                  Eigen::VectorXd& top, Eigen::VectorXd& tail, Eigen::VectorXd& scratch) {
  const Eigen::Index rows = qr.qr.rows(), ni = qr.qr.cols();
  if (rows == 12 && ni == 9) return condense_rhs_fixed<12, 9>(qr, r, top, tail);
  if (rows == 8 && ni == 6) return condense_rhs_fixed<8, 6>(qr, r, top, tail);
  scratch = r;
  scratch.applyOnTheLeft(Eigen::householderSequence(qr.qr, qr.h).transpose());
  top = scratch.head(ni);
  qr.qr.topLeftCorner(ni, ni).triangularView<Eigen::Upper>().solveInPlace(top);
  tail = scratch.tail(r.size() - ni);
}

}  // namespace stickslip
