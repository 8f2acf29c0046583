// Staged evaluation of a function of the parameters over a grid: record once, then evaluate the
// part that depends on the row parameter once per row and only the rest per point.
//
// Why: a region map evaluates the same function (here: belt_rhs -> equilibrium -> AD Jacobian ->
// characteristic polynomial -> Hurwitz determinants) at nx * ny points of a plane where one
// parameter (y) is constant along a row. Most of that work (the Stribeck exponentials, the
// divisions, every derivative that does not involve the x parameter) is the same along a row.
// Recording the function once with the traced scalar `Staged` gives its computational graph;
// each node gets a level (0: constant, 1: depends on y only, 2: depends on x). Level-1 nodes are
// evaluated once per row, level-2 nodes once per point, as tight loops over a block of points
// (vectorised by the compiler). Nothing here knows the model: it is the same idea as tracing in
// JAX, restricted to the scalar operations that the model's templates use.
//
// Exactness: replay performs the same IEEE double operations in the same order as evaluating the
// templates with double; recording folds operations on constants and the identities x + 0, x - 0,
// 0 - x = -x, x * 1, x * (-1) = -x, x * 0 = 0, x / 1, which are exact for finite x (up to the sign
// of a zero), and a + (-b) = a - b, a - (-b) = a + b, -(-a) = a, which are exact. So labels equal those of the direct evaluation (tests/test_staged.cpp).
//
// Branches: a comparison of traced values (e.g. |v| branching on v < 0 in Dual's abs) returns
// its result at the recording point and is recorded as a guard. Replay checks every guard: a row
// whose level-1 guards fail, or a point whose level-2 guards fail, must be evaluated directly by
// the caller (eval_block reports which).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>


namespace stickslip {

namespace staged {
enum class Op : std::uint8_t {
  constant, input_x, input_y, add, sub, mul, div, neg, exp, log, sqrt, abs, pow, sin, cos, tan, tanh, atan
};
enum class Cmp : std::uint8_t { lt, le, gt, ge, eq, ne };
/// One recorded operation: a node of the graph.
struct Node {
  Op op = Op::constant;         ///< the operation (constant and inputs: none)
  /// @var Node::a
  /// The first operand's node id (-1: none).
  std::int32_t a = -1, b = -1;  ///< operand node ids
  double c = 0;                 ///< value of a constant, exponent of pow
};
/// One recorded comparison, checked on replay.
struct Guard {
  Cmp cmp;            ///< the comparison
  /// @var Guard::a
  /// The left operand's node id.
  std::int32_t a, b;  ///< operand node ids (constants are nodes too)
  bool expected;      ///< the outcome at the recording point
};
/// Graph under construction; the traced operations append to the active recorder of the thread.
struct Recorder {
  std::vector<Node> nodes;    ///< the graph, by node id
  std::vector<Guard> guards;  ///< the comparisons, in order
  /// Append n; its node id.
  std::int32_t add(const Node& n) {
    nodes.push_back(n);
    return static_cast<std::int32_t>(nodes.size() - 1);
  }
};
Recorder*& active_recorder();
}  // namespace staged

/// The traced scalar: a node of the active recorder (id >= 0) or a constant (id < 0), with its
/// value at the recording point (used for comparisons and constant folding).
struct Staged {
  std::int32_t id = -1;  ///< the node id; < 0: a constant
  double v = 0;          ///< the value at the recording point
  Staged() = default;
  /// A constant (implicit, like a scalar).
  Staged(double x) : v(x) {}  // NOLINT: constants convert implicitly, like a scalar
  /// Node `node` of the active recorder, of value x at the recording point.
  Staged(std::int32_t node, double x) : id(node), v(x) {}
  bool is_const() const { return id < 0; }  ///< a constant, not a node

  Staged& operator+=(const Staged& o);  ///< *this = *this + o
  Staged& operator-=(const Staged& o);  ///< *this = *this - o
  Staged& operator*=(const Staged& o);  ///< *this = *this * o
  Staged& operator/=(const Staged& o);  ///< *this = *this / o
};

namespace staged {
inline std::int32_t node_of(const Staged& s) {
  if (s.id >= 0) return s.id;
  return active_recorder()->add({Op::constant, -1, -1, s.v});
}
inline Staged emit(Op op, const Staged& a, const Staged& b, double value, double c = 0) {
  const std::int32_t ia = node_of(a), ib = (op >= Op::neg) ? -1 : node_of(b);
  return Staged(active_recorder()->add({op, ia, ib, c}), value);
}
bool compare(Cmp cmp, const Staged& a, const Staged& b);
}  // namespace staged

inline Staged operator-(const Staged& a);
/// +a.
inline Staged operator+(const Staged& a) { return a; }
/// -a, recorded (folded for a constant; -(-x) = x).
inline Staged operator-(const Staged& a) {
  if (a.is_const()) return Staged(-a.v);
  if (a.id >= 0) {  // -(-x) = x
    const staged::Node& n = staged::active_recorder()->nodes[static_cast<std::size_t>(a.id)];
    if (n.op == staged::Op::neg) return Staged(n.a, -a.v);
  }
  return staged::emit(staged::Op::neg, a, a, -a.v);
}
namespace staged {
/// The operand of s if s is a recorded negation, else -1 (IEEE: a + (-b) is a - b, bit for bit).
inline std::int32_t negated(const Staged& s) {
  if (s.is_const()) return -1;
  const Node& n = active_recorder()->nodes[static_cast<std::size_t>(s.id)];
  return n.op == Op::neg ? n.a : -1;
}
}  // namespace staged
/// a + b, recorded (folded: constants, x + 0, a + (-b) = a - b).
inline Staged operator+(const Staged& a, const Staged& b) {
  const double v = a.v + b.v;
  if (a.is_const() && b.is_const()) return Staged(v);
  if (a.is_const() && a.v == 0) return b;
  if (b.is_const() && b.v == 0) return a;
  if (const auto nb = staged::negated(b); nb >= 0)
    return Staged(staged::active_recorder()->add({staged::Op::sub, staged::node_of(a), nb}), v);
  return staged::emit(staged::Op::add, a, b, v);
}
/// a - b, recorded (folded: constants, x - 0, 0 - x = -x, a - (-b) = a + b).
inline Staged operator-(const Staged& a, const Staged& b) {
  const double v = a.v - b.v;
  if (a.is_const() && b.is_const()) return Staged(v);
  if (b.is_const() && b.v == 0) return a;
  if (a.is_const() && a.v == 0) return -b;
  if (const auto nb = staged::negated(b); nb >= 0)
    return Staged(staged::active_recorder()->add({staged::Op::add, staged::node_of(a), nb}), v);
  return staged::emit(staged::Op::sub, a, b, v);
}
/// a b, recorded (folded: constants, x * 0 = 0, x * 1, x * (-1) = -x).
inline Staged operator*(const Staged& a, const Staged& b) {
  const double v = a.v * b.v;
  if (a.is_const() && b.is_const()) return Staged(v);
  for (const auto* k : {&a, &b}) {
    const Staged& other = (k == &a) ? b : a;
    if (k->is_const()) {
      if (k->v == 0) return Staged(0.0);
      if (k->v == 1) return other;
      if (k->v == -1) return -other;
    }
  }
  return staged::emit(staged::Op::mul, a, b, v);
}
/// a / b, recorded (folded: constants, x / 1, 0 / b = 0 for b != 0).
inline Staged operator/(const Staged& a, const Staged& b) {
  const double v = a.v / b.v;
  if (a.is_const() && b.is_const()) return Staged(v);
  if (b.is_const() && b.v == 1) return a;
  if (a.is_const() && a.v == 0 && b.v != 0) return Staged(0.0);
  return staged::emit(staged::Op::div, a, b, v);
}
inline Staged& Staged::operator+=(const Staged& o) { return *this = *this + o; }
inline Staged& Staged::operator-=(const Staged& o) { return *this = *this - o; }
inline Staged& Staged::operator*=(const Staged& o) { return *this = *this * o; }
inline Staged& Staged::operator/=(const Staged& o) { return *this = *this / o; }

/// The traced elementary function NAME, recorded as operation OP (folded for a constant).
#define STICKSLIP_STAGED_UNARY(NAME, OP)                                   \
  inline Staged NAME(const Staged& a) {                                    \
    const double v = std::NAME(a.v);                                       \
    if (a.is_const()) return Staged(v);                                    \
    return staged::emit(staged::Op::OP, a, a, v);                          \
  }
/// @fn Staged exp(const Staged& a)
/// exp(a), recorded (folded for a constant).
/// @fn Staged log(const Staged& a)
/// log(a), recorded (folded for a constant).
/// @fn Staged sqrt(const Staged& a)
/// sqrt(a), recorded (folded for a constant).
/// @fn Staged abs(const Staged& a)
/// abs(a), recorded (folded for a constant).
/// @fn Staged sin(const Staged& a)
/// sin(a), recorded (folded for a constant).
/// @fn Staged cos(const Staged& a)
/// cos(a), recorded (folded for a constant).
/// @fn Staged tan(const Staged& a)
/// tan(a), recorded (folded for a constant).
/// @fn Staged tanh(const Staged& a)
/// tanh(a), recorded (folded for a constant).
/// @fn Staged atan(const Staged& a)
/// atan(a), recorded (folded for a constant).
STICKSLIP_STAGED_UNARY(exp, exp)
STICKSLIP_STAGED_UNARY(log, log)
STICKSLIP_STAGED_UNARY(sqrt, sqrt)
STICKSLIP_STAGED_UNARY(abs, abs)
STICKSLIP_STAGED_UNARY(sin, sin)
STICKSLIP_STAGED_UNARY(cos, cos)
STICKSLIP_STAGED_UNARY(tan, tan)
STICKSLIP_STAGED_UNARY(tanh, tanh)
STICKSLIP_STAGED_UNARY(atan, atan)
#undef STICKSLIP_STAGED_UNARY
/// a^e with a constant exponent e, recorded (folded for a constant).
inline Staged pow(const Staged& a, double e) {
  const double v = std::pow(a.v, e);
  if (a.is_const()) return Staged(v);
  return staged::emit(staged::Op::pow, a, a, v, e);
}
/// The value at the recording point is finite.
inline bool isfinite(const Staged& a) { return std::isfinite(a.v); }
/// The plain value at the recording point (autodiff.hpp's value_of for the traced scalar).
inline double value_of(const Staged& a) { return a.v; }

/// The comparison OP of traced values: its result at the recording point, recorded as a guard
/// (staged::compare).
#define STICKSLIP_STAGED_CMP(OP, CMP)                                                            \
  inline bool operator OP(const Staged& a, const Staged& b) {                                    \
    return staged::compare(staged::Cmp::CMP, a, b);                                              \
  }                                                                                              \
  inline bool operator OP(const Staged& a, double b) { return a OP Staged(b); }                  \
  inline bool operator OP(double a, const Staged& b) { return Staged(a) OP b; }
/// @fn bool operator<(const Staged& a, const Staged& b)
/// a < b at the recording point, recorded as a guard.
/// @fn bool operator<(const Staged& a, double b)
/// a < b with a constant b, recorded as a guard.
/// @fn bool operator<(double a, const Staged& b)
/// a < b with a constant a, recorded as a guard.
/// @fn bool operator<=(const Staged& a, const Staged& b)
/// a <= b at the recording point, recorded as a guard.
/// @fn bool operator<=(const Staged& a, double b)
/// a <= b with a constant b, recorded as a guard.
/// @fn bool operator<=(double a, const Staged& b)
/// a <= b with a constant a, recorded as a guard.
/// @fn bool operator>(const Staged& a, const Staged& b)
/// a > b at the recording point, recorded as a guard.
/// @fn bool operator>(const Staged& a, double b)
/// a > b with a constant b, recorded as a guard.
/// @fn bool operator>(double a, const Staged& b)
/// a > b with a constant a, recorded as a guard.
/// @fn bool operator>=(const Staged& a, const Staged& b)
/// a >= b at the recording point, recorded as a guard.
/// @fn bool operator>=(const Staged& a, double b)
/// a >= b with a constant b, recorded as a guard.
/// @fn bool operator>=(double a, const Staged& b)
/// a >= b with a constant a, recorded as a guard.
/// @fn bool operator==(const Staged& a, const Staged& b)
/// a == b at the recording point, recorded as a guard.
/// @fn bool operator==(const Staged& a, double b)
/// a == b with a constant b, recorded as a guard.
/// @fn bool operator==(double a, const Staged& b)
/// a == b with a constant a, recorded as a guard.
/// @fn bool operator!=(const Staged& a, const Staged& b)
/// a != b at the recording point, recorded as a guard.
/// @fn bool operator!=(const Staged& a, double b)
/// a != b with a constant b, recorded as a guard.
/// @fn bool operator!=(double a, const Staged& b)
/// a != b with a constant a, recorded as a guard.
STICKSLIP_STAGED_CMP(<, lt)
STICKSLIP_STAGED_CMP(<=, le)
STICKSLIP_STAGED_CMP(>, gt)
STICKSLIP_STAGED_CMP(>=, ge)
STICKSLIP_STAGED_CMP(==, eq)
STICKSLIP_STAGED_CMP(!=, ne)
#undef STICKSLIP_STAGED_CMP

/// A recorded function of the parameters with parameter x varying along a row and y per row.
class StagedProgram {
 public:
  /// Record f(const Staged* p) -> std::vector<Staged> at the parameters p0, with p0[ix] and
  /// p0[iy] as the traced inputs and every other parameter a constant.
  template <class F>
  static StagedProgram record(F&& f, const std::vector<double>& p0, std::size_t ix, std::size_t iy) {
    staged::Recorder rec;
    staged::Recorder*& active = staged::active_recorder();
    staged::Recorder* saved = active;
    active = &rec;
    std::vector<Staged> p(p0.size());
    for (std::size_t i = 0; i < p0.size(); ++i) p[i] = Staged(p0[i]);
    p[ix] = Staged(rec.add({staged::Op::input_x}), p0[ix]);
    p[iy] = Staged(rec.add({staged::Op::input_y}), p0[iy]);
    std::vector<Staged> out;
    try {
      out = f(static_cast<const Staged*>(p.data()));
    } catch (...) {
      active = saved;
      throw;
    }
    active = saved;
    return StagedProgram(std::move(rec), out);
  }

  std::size_t outputs() const { return outputs_.size(); }  ///< the number of outputs of f
  std::size_t row_ops() const { return row_nodes_.size(); }  ///< operations per row (level 1)
  std::size_t point_ops() const { return point_nodes_.size(); }  ///< operations per point (level 2)

  /// Scratch space of one thread.
  struct Workspace {
    std::vector<double> scalar;  ///< value of every node of level <= 1 (by node id)
    std::vector<double> block;   ///< level-2 nodes, block_size values each
    std::vector<std::uint8_t> ok;  ///< per point of a block: its level-2 guards hold (eval_block)
  };
  static constexpr std::size_t block_size = 256;  ///< the most points of one eval_block

  /// Evaluate the row-invariant part at y. Returns false if a level-1 guard fails (the caller must
  /// evaluate this row directly).
  bool begin_row(double y, Workspace& ws) const;
  /// Evaluate the outputs at x = xs[0..n) (n <= block_size) after begin_row. out[k] points to the
  /// n values of output k (into the workspace, or to one broadcast scalar when `stride[k]` is 0).
  /// ws.ok[i] = 0 marks points whose level-2 guards fail (evaluate those directly); returns how
  /// many there are (ws.ok is not touched when the program has no level-2 guards).
  std::size_t eval_block(const double* xs, std::size_t n, Workspace& ws, const double** out,
                  std::size_t* stride) const;

  /// labels[i] = 1 + the first c for which the output which[c] at point i is not > 0, else 0
  /// (the Routh-Hurwitz labelling of a region map; NaN counts as failing).
  static void first_not_positive(const std::vector<std::size_t>& which, const double* const* out,
                                 const std::size_t* stride, std::size_t n, std::int8_t* labels);

 private:
  StagedProgram(staged::Recorder rec, const std::vector<Staged>& out);

  std::vector<staged::Node> nodes_;
  std::vector<std::uint8_t> level_;
  std::vector<std::int32_t> slot_;  ///< level-2 nodes: index of its block buffer
  std::vector<std::int32_t> row_nodes_, point_nodes_;
  std::vector<staged::Guard> row_guards_, point_guards_;
  std::vector<std::int32_t> outputs_;
  std::vector<double> output_constants_;  ///< outputs that folded to constants
  std::size_t slots_ = 0;
};

}  // namespace stickslip

namespace Eigen {
/// Eigen's traits of the traced scalar: a real, signed, non-integer scalar (so that Eigen
/// matrices of Staged work).
template <>
struct NumTraits<stickslip::Staged> : NumTraits<double> {
  using Real = stickslip::Staged;        ///< its real type: itself
  using NonInteger = stickslip::Staged;  ///< its non-integer type: itself
  using Nested = stickslip::Staged;      ///< held by value in expressions
  using Literal = double;                ///< literals are doubles
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1, ReadCost = 1,
         AddCost = 1, MulCost = 1 };
};
/// A Staged with a double in an Eigen expression gives a Staged.
template <typename BinaryOp>
struct ScalarBinaryOpTraits<stickslip::Staged, double, BinaryOp> {
  using ReturnType = stickslip::Staged;  ///< the result's scalar
};
/// A double with a Staged in an Eigen expression gives a Staged.
template <typename BinaryOp>
struct ScalarBinaryOpTraits<double, stickslip::Staged, BinaryOp> {
  using ReturnType = stickslip::Staged;  ///< the result's scalar
};
}  // namespace Eigen
