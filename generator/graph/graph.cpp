#include "graph/graph.h"

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <utility>

namespace irkgen::graph {

const char* op_name(Op op) {
  switch (op) {
#define IRKGEN_NAME(name) \
  case Op::name:          \
    return #name;
    IRKGEN_GRAPH_OPS(IRKGEN_NAME)
#undef IRKGEN_NAME
  }
  return "?";
}

bool is_binary(Op op) {
  switch (op) {
    case Op::Add: case Op::Sub: case Op::Mul: case Op::Div: case Op::Pow:
    case Op::Atan2: case Op::Min: case Op::Max:
      return true;
    default:
      return false;
  }
}

bool is_unary(Op op) { return op != Op::Const && op != Op::Input && !is_binary(op); }

std::size_t Graph::KeyHash::operator()(const Node& n) const {
  std::size_t h = std::hash<int>()(static_cast<int>(n.op));
  auto mix = [&h](std::size_t v) { h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2); };
  mix(std::hash<NodeId>()(n.a));
  mix(std::hash<NodeId>()(n.b));
  mix(std::isnan(n.value) ? 0 : std::hash<long double>()(n.value));
  mix(std::hash<int>()(static_cast<int>(n.input_kind) * 1000003 + n.input_index));
  return h;
}

bool Graph::KeyEqual::operator()(const Node& x, const Node& y) const {
  // Constants compare by ==, except that -0 and +0 are kept apart (they
  // print differently) and every NaN is one node, so that folding to NaN
  // (refused before printing) still builds the same graph on every run.
  const bool same_value = x.value == y.value || (std::isnan(x.value) && std::isnan(y.value));
  return x.op == y.op && x.a == y.a && x.b == y.b && same_value &&
         std::signbit(x.value) == std::signbit(y.value) && x.input_kind == y.input_kind &&
         x.input_index == y.input_index;
}

NodeId Graph::intern(const Node& n) {
  auto it = index_.find(n);
  if (it != index_.end()) return it->second;
  const NodeId id = static_cast<NodeId>(nodes_.size());
  nodes_.push_back(n);
  index_.emplace(n, id);
  return id;
}

NodeId Graph::constant(long double value) {
  Node n;
  n.op = Op::Const;
  n.value = value == 0 ? 0.0L : value;  // one zero: -0 and +0 act alike in sums
  if (std::isnan(value)) n.value = std::numeric_limits<long double>::quiet_NaN();  // one NaN
  return intern(n);
}

NodeId Graph::input(InputKind kind, int index) {
  Node n;
  n.op = Op::Input;
  n.input_kind = kind;
  n.input_index = index;
  return intern(n);
}

NodeId Graph::fold_unary(Op op, long double a) {
  switch (op) {
    case Op::Neg: return constant(-a);
    case Op::Sin: return constant(std::sin(a));
    case Op::Cos: return constant(std::cos(a));
    case Op::Tan: return constant(std::tan(a));
    case Op::Asin: return constant(std::asin(a));
    case Op::Acos: return constant(std::acos(a));
    case Op::Atan: return constant(std::atan(a));
    case Op::Sinh: return constant(std::sinh(a));
    case Op::Cosh: return constant(std::cosh(a));
    case Op::Tanh: return constant(std::tanh(a));
    case Op::Exp: return constant(std::exp(a));
    case Op::Log: return constant(std::log(a));
    case Op::Sqrt: return constant(std::sqrt(a));
    case Op::Abs: return constant(std::fabs(a));
    case Op::Sign: return constant(a > 0 ? 1.0L : (a < 0 ? -1.0L : 0.0L));
    default: break;
  }
  return -1;
}

NodeId Graph::unary(Op op, NodeId a) {
  const Node& na = node(a);
  if (na.op == Op::Const) return fold_unary(op, na.value);
  if (op == Op::Neg && na.op == Op::Neg) return na.a;  // -(-x) = x
  if (op == Op::Neg && na.op == Op::Sub) return sub(na.b, na.a);  // -(x-y) = y-x
  if (op == Op::Abs && (na.op == Op::Abs || na.op == Op::Exp)) return a;
  Node n;
  n.op = op;
  n.a = a;
  return intern(n);
}

NodeId Graph::binary(Op op, NodeId a, NodeId b) {
  const Node& na = node(a);
  const Node& nb = node(b);
  if (na.op == Op::Const && nb.op == Op::Const) {
    const long double x = na.value, y = nb.value;
    switch (op) {
      case Op::Add: return constant(x + y);
      case Op::Sub: return constant(x - y);
      case Op::Mul: return constant(x * y);
      case Op::Div: return constant(x / y);
      case Op::Pow: return constant(std::pow(x, y));
      case Op::Atan2: return constant(std::atan2(x, y));
      case Op::Min: return constant(x < y ? x : y);
      case Op::Max: return constant(x > y ? x : y);
      default: break;
    }
  }
  return simplify_binary(op, a, b);
}

NodeId Graph::simplify_binary(Op op, NodeId a, NodeId b) {
  const Node na = node(a);
  const Node nb = node(b);
  const bool commutative = op == Op::Add || op == Op::Mul || op == Op::Min || op == Op::Max;
  switch (op) {
    case Op::Add:
      if (is_zero(a)) return b;
      if (is_zero(b)) return a;
      if (nb.op == Op::Neg) return sub(a, nb.a);
      if (na.op == Op::Neg) return sub(b, na.a);
      if (a == b) return mul(constant(2), a);  // the derivative of x*x: 2x, which constants fold into
      break;
    case Op::Sub:
      if (is_zero(b)) return a;
      if (is_zero(a)) return neg(b);
      if (a == b) return constant(0);
      if (nb.op == Op::Neg) return add(a, nb.a);
      break;
    case Op::Mul:
      if (is_zero(a) || is_zero(b)) return constant(0);
      if (is_constant(a, 1)) return b;
      if (is_constant(b, 1)) return a;
      if (is_constant(a, -1)) return neg(b);
      if (is_constant(b, -1)) return neg(a);
      if (na.op == Op::Neg) return neg(mul(na.a, b));
      if (nb.op == Op::Neg) return neg(mul(a, nb.a));
      // Constants first, and c1*(c2*x) = (c1*c2)*x.
      if (nb.op == Op::Const && na.op != Op::Const) return mul(b, a);
      if (na.op == Op::Const && nb.op == Op::Mul && is_constant(nb.a))
        return mul(constant(na.value * node(nb.a).value), nb.b);
      break;
    case Op::Div:
      if (is_zero(a)) return constant(0);
      if (is_constant(b, 1)) return a;
      if (is_constant(b, -1)) return neg(a);
      // Multiplication by the reciprocal: one rounding at generation time
      // instead of a division on the target (14 cycles on a Cortex-M4F).
      if (nb.op == Op::Const) return mul(constant(1.0L / nb.value), a);
      if (na.op == Op::Neg) return neg(div(na.a, b));
      if (nb.op == Op::Neg) return neg(div(a, nb.a));
      break;
    case Op::Pow:
      if (nb.op == Op::Const) {
        const long double e = nb.value;
        if (e == 0) return constant(1);
        if (e == 1) return a;
        if (e == 2) return mul(a, a);
        if (e == 3) return mul(mul(a, a), a);
        if (e == -1) return div(constant(1), a);
        if (e == -2) return div(constant(1), mul(a, a));
        if (e == 0.5L) return unary(Op::Sqrt, a);
      }
      break;
    default:
      break;
  }
  Node n;
  n.op = op;
  n.a = a;
  n.b = b;
  if (commutative && n.a > n.b && !(node(n.b).op == Op::Const)) std::swap(n.a, n.b);
  if (commutative && node(n.b).op == Op::Const && node(n.a).op != Op::Const) std::swap(n.a, n.b);
  return intern(n);
}

std::string Graph::to_string(NodeId id) const {
  const Node& n = node(id);
  std::ostringstream os;
  switch (n.op) {
    case Op::Const:
      os.precision(21);
      os << static_cast<double>(n.value);
      break;
    case Op::Input: {
      static const char* kinds[] = {"t", "x", "u", "p", "xdot", "z"};
      os << kinds[static_cast<int>(n.input_kind)];
      if (n.input_kind != InputKind::Time) os << '[' << n.input_index << ']';
      break;
    }
    case Op::Add: os << '(' << to_string(n.a) << " + " << to_string(n.b) << ')'; break;
    case Op::Sub: os << '(' << to_string(n.a) << " - " << to_string(n.b) << ')'; break;
    case Op::Mul: os << '(' << to_string(n.a) << " * " << to_string(n.b) << ')'; break;
    case Op::Div: os << '(' << to_string(n.a) << " / " << to_string(n.b) << ')'; break;
    case Op::Neg: os << "(-" << to_string(n.a) << ')'; break;
    default:
      os << op_name(n.op) << '(' << to_string(n.a);
      if (n.b >= 0) os << ", " << to_string(n.b);
      os << ')';
  }
  return os.str();
}

}  // namespace irkgen::graph
