#include "graph/derivative.h"

#include <stdexcept>
#include <unordered_map>

namespace irkgen::graph {
namespace {

class Differentiator {
 public:
  Differentiator(Graph& g, NodeId var) : g_(g), var_(var) {}

  NodeId operator()(NodeId id) {
    auto it = memo_.find(id);
    if (it != memo_.end()) return it->second;
    const NodeId d = rule(id);
    memo_.emplace(id, d);
    return d;
  }

 private:
  NodeId rule(NodeId id) {
    const Node n = g_.node(id);
    switch (n.op) {
      case Op::Const: return g_.constant(0);
      case Op::Input: return g_.constant(id == var_ ? 1 : 0);
      default: break;
    }
    const NodeId a = n.a, b = n.b;
    const NodeId da = (*this)(a);
    if (is_unary(n.op)) {
      if (g_.is_zero(da)) return g_.constant(0);
      // sqrt(a)' = (0.5 da) / sqrt(a): for a norm, da = 2 x folds to x, and
      // x / |x| is a node the values already have.
      if (n.op == Op::Sqrt) return g_.div(g_.mul(g_.constant(0.5L), da), id);
      return g_.mul(unary_factor(n.op, a, id), da);
    }
    const NodeId db = (*this)(b);
    if (g_.is_zero(da) && g_.is_zero(db)) return g_.constant(0);
    switch (n.op) {
      case Op::Add: return g_.add(da, db);
      case Op::Sub: return g_.sub(da, db);
      case Op::Mul: return g_.add(g_.mul(da, b), g_.mul(a, db));
      case Op::Div:  // (da - (a/b) db) / b
        return g_.div(g_.sub(da, g_.mul(id, db)), b);
      case Op::Pow:
        if (g_.is_zero(db)) {  // b constant in var: b a^(b-1) da
          return g_.mul(g_.mul(b, g_.binary(Op::Pow, a, g_.sub(b, g_.constant(1)))), da);
        }
        // a^b (db log a + b da / a)
        return g_.mul(id, g_.add(g_.mul(db, g_.unary(Op::Log, a)), g_.div(g_.mul(b, da), a)));
      case Op::Atan2: {  // atan2(a, b)' = (b da - a db) / (a^2 + b^2)
        const NodeId r2 = g_.add(g_.mul(a, a), g_.mul(b, b));
        return g_.div(g_.sub(g_.mul(b, da), g_.mul(a, db)), r2);
      }
      case Op::Min:
      case Op::Max: {  // select the derivative of the active argument
        const NodeId diff = n.op == Op::Min ? g_.sub(b, a) : g_.sub(a, b);
        // w = 1 where a is active: (1 + sign(diff)) / 2, ties split evenly
        const NodeId w = g_.mul(g_.constant(0.5L), g_.add(g_.constant(1), g_.unary(Op::Sign, diff)));
        return g_.add(g_.mul(w, da), g_.mul(g_.sub(g_.constant(1), w), db));
      }
      default: break;
    }
    throw std::logic_error("differentiate: unhandled binary op");
  }

  // d f(a) / d a for unary f; self is the node f(a).
  NodeId unary_factor(Op op, NodeId a, NodeId self) {
    const NodeId one = g_.constant(1);
    switch (op) {
      case Op::Neg: return g_.constant(-1);
      case Op::Sin: return g_.unary(Op::Cos, a);
      case Op::Cos: return g_.neg(g_.unary(Op::Sin, a));
      case Op::Tan: return g_.add(one, g_.mul(self, self));
      case Op::Asin: return g_.div(one, g_.unary(Op::Sqrt, g_.sub(one, g_.mul(a, a))));
      case Op::Acos: return g_.neg(g_.div(one, g_.unary(Op::Sqrt, g_.sub(one, g_.mul(a, a)))));
      case Op::Atan: return g_.div(one, g_.add(one, g_.mul(a, a)));
      case Op::Sinh: return g_.unary(Op::Cosh, a);
      case Op::Cosh: return g_.unary(Op::Sinh, a);
      case Op::Tanh: return g_.sub(one, g_.mul(self, self));
      case Op::Exp: return self;
      case Op::Log: return g_.div(one, a);
      case Op::Abs: return g_.unary(Op::Sign, a);
      case Op::Sign: return g_.constant(0);
      default: break;
    }
    throw std::logic_error("differentiate: unhandled unary op");
  }

  Graph& g_;
  NodeId var_;
  std::unordered_map<NodeId, NodeId> memo_;
};

}  // namespace

NodeId differentiate(Graph& g, NodeId expr, NodeId var) { return Differentiator(g, var)(expr); }

std::vector<std::vector<NodeId>> jacobian(Graph& g, const std::vector<NodeId>& exprs,
                                          const std::vector<NodeId>& vars) {
  std::vector<std::vector<NodeId>> jac(exprs.size(), std::vector<NodeId>(vars.size()));
  for (std::size_t j = 0; j < vars.size(); ++j) {
    Differentiator d(g, vars[j]);  // one memo per variable: shared across rows
    for (std::size_t i = 0; i < exprs.size(); ++i) jac[i][j] = d(exprs[i]);
  }
  return jac;
}

}  // namespace irkgen::graph
