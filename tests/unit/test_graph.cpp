// The expression DAG: hash-consing, simplification, and symbolic derivatives
// checked against central differences of a numeric evaluation.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "graph/derivative.h"
#include "graph/graph.h"

namespace {

using namespace irkgen::graph;

// Numeric evaluation of a node with state inputs x (the test's own
// interpreter, independent of the C printer).
double evaluate(const Graph& g, NodeId id, const std::vector<double>& x) {
  const Node& n = g.node(id);
  auto a = [&] { return evaluate(g, n.a, x); };
  auto b = [&] { return evaluate(g, n.b, x); };
  switch (n.op) {
    case Op::Const: return static_cast<double>(n.value);
    case Op::Input: return x[static_cast<std::size_t>(n.input_index)];
    case Op::Add: return a() + b();
    case Op::Sub: return a() - b();
    case Op::Mul: return a() * b();
    case Op::Div: return a() / b();
    case Op::Neg: return -a();
    case Op::Pow: return std::pow(a(), b());
    case Op::Atan2: return std::atan2(a(), b());
    case Op::Min: return std::fmin(a(), b());
    case Op::Max: return std::fmax(a(), b());
    case Op::Sin: return std::sin(a());
    case Op::Cos: return std::cos(a());
    case Op::Tan: return std::tan(a());
    case Op::Asin: return std::asin(a());
    case Op::Acos: return std::acos(a());
    case Op::Atan: return std::atan(a());
    case Op::Sinh: return std::sinh(a());
    case Op::Cosh: return std::cosh(a());
    case Op::Tanh: return std::tanh(a());
    case Op::Exp: return std::exp(a());
    case Op::Log: return std::log(a());
    case Op::Sqrt: return std::sqrt(a());
    case Op::Abs: return std::fabs(a());
    case Op::Sign: return a() > 0 ? 1.0 : (a() < 0 ? -1.0 : 0.0);
  }
  return NAN;
}

TEST(Graph, HashConsingSharesIdenticalNodes) {
  Graph g;
  const NodeId x = g.input(InputKind::State, 0), y = g.input(InputKind::State, 1);
  EXPECT_EQ(g.mul(g.add(x, y), g.unary(Op::Sin, x)), g.mul(g.add(y, x), g.unary(Op::Sin, x)));
  EXPECT_EQ(g.constant(2.5), g.constant(2.5));
}

TEST(Graph, Simplification) {
  Graph g;
  const NodeId x = g.input(InputKind::State, 0);
  EXPECT_EQ(g.add(x, g.constant(0)), x);
  EXPECT_EQ(g.mul(g.constant(1), x), x);
  EXPECT_TRUE(g.is_zero(g.mul(x, g.constant(0))));
  EXPECT_TRUE(g.is_zero(g.sub(x, x)));
  EXPECT_EQ(g.neg(g.neg(x)), x);
  EXPECT_EQ(g.binary(Op::Pow, x, g.constant(1)), x);
  EXPECT_EQ(g.binary(Op::Pow, x, g.constant(2)), g.mul(x, x));
  EXPECT_TRUE(g.is_constant(g.mul(g.constant(3), g.constant(4)), 12));
  // Division by a constant becomes multiplication by its reciprocal.
  EXPECT_EQ(g.node(g.div(x, g.constant(4))).op, Op::Mul);
}

struct Case {
  const char* name;
  std::function<NodeId(Graph&, NodeId, NodeId)> build;
  double x, y;
};

class Derivative : public ::testing::TestWithParam<Case> {};

TEST_P(Derivative, MatchesCentralDifferences) {
  Graph g;
  const NodeId x = g.input(InputKind::State, 0), y = g.input(InputKind::State, 1);
  const NodeId f = GetParam().build(g, x, y);
  const std::vector<double> at{GetParam().x, GetParam().y};
  for (int var = 0; var < 2; ++var) {
    const NodeId d = differentiate(g, f, var == 0 ? x : y);
    const double h = 1e-6 * std::fmax(1.0, std::fabs(at[static_cast<std::size_t>(var)]));
    std::vector<double> plus = at, minus = at;
    plus[static_cast<std::size_t>(var)] += h;
    minus[static_cast<std::size_t>(var)] -= h;
    const double fd = (evaluate(g, f, plus) - evaluate(g, f, minus)) / (2 * h);
    EXPECT_NEAR(evaluate(g, d, at), fd, 1e-7 * std::fmax(1.0, std::fabs(fd))) << g.to_string(d);
  }
}

const Case kCases[] = {
    {"poly", [](Graph& g, NodeId x, NodeId y) { return g.add(g.mul(x, g.mul(x, y)), g.mul(g.constant(3), y)); }, 1.3, -0.7},
    {"quotient", [](Graph& g, NodeId x, NodeId y) { return g.div(g.unary(Op::Sin, x), g.add(y, g.constant(2))); }, 0.4, 0.9},
    {"pow_const", [](Graph& g, NodeId x, NodeId) { return g.binary(Op::Pow, x, g.constant(2.7)); }, 1.6, 0},
    {"pow_var", [](Graph& g, NodeId x, NodeId y) { return g.binary(Op::Pow, x, y); }, 1.6, 0.8},
    {"atan2", [](Graph& g, NodeId x, NodeId y) { return g.binary(Op::Atan2, y, x); }, 0.5, -1.2},
    {"min", [](Graph& g, NodeId x, NodeId y) { return g.binary(Op::Min, g.mul(x, x), y); }, 0.5, 1.2},
    {"max", [](Graph& g, NodeId x, NodeId y) { return g.binary(Op::Max, g.mul(x, x), y); }, 0.5, 1.2},
    {"abs", [](Graph& g, NodeId x, NodeId y) { return g.mul(g.unary(Op::Abs, x), y); }, -0.5, 1.2},
    {"tan", [](Graph& g, NodeId x, NodeId) { return g.unary(Op::Tan, x); }, 0.3, 0},
    {"asin_acos", [](Graph& g, NodeId x, NodeId y) { return g.add(g.unary(Op::Asin, x), g.unary(Op::Acos, y)); }, 0.3, -0.4},
    {"atan", [](Graph& g, NodeId x, NodeId) { return g.unary(Op::Atan, x); }, 2.0, 0},
    {"hyperbolic", [](Graph& g, NodeId x, NodeId y) {
       return g.add(g.unary(Op::Sinh, x), g.mul(g.unary(Op::Cosh, y), g.unary(Op::Tanh, x)));
     }, 0.7, -0.2},
    {"exp_log_sqrt", [](Graph& g, NodeId x, NodeId y) {
       return g.mul(g.unary(Op::Exp, x), g.unary(Op::Log, g.unary(Op::Sqrt, y)));
     }, 0.2, 2.5},
};

INSTANTIATE_TEST_SUITE_P(Rules, Derivative, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

TEST(Graph, JacobianHasStructuralZeros) {
  Graph g;
  const NodeId x = g.input(InputKind::State, 0), y = g.input(InputKind::State, 1);
  const auto jac = jacobian(g, {g.unary(Op::Sin, x), g.add(x, y)}, {x, y});
  EXPECT_FALSE(g.is_zero(jac[0][0]));
  EXPECT_TRUE(g.is_zero(jac[0][1]));
  EXPECT_TRUE(g.is_constant(jac[1][0], 1));
  EXPECT_TRUE(g.is_constant(jac[1][1], 1));
}

}  // namespace
