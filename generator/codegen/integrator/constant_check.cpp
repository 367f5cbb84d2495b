#include "codegen/integrator/constant_check.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace irkgen::codegen {
namespace {

bool representable(long double value, Precision precision) {
  return precision == Precision::Single ? std::isfinite(static_cast<float>(value))
                                        : std::isfinite(static_cast<double>(value));
}

// Walks the nodes a root reaches, sharing `seen` across roots so every node
// is visited once per check.
class ConstantFinder {
 public:
  ConstantFinder(const graph::Graph& g, Precision precision)
      : g_(g), precision_(precision), seen_(g.size(), false) {}

  // The first unrepresentable constant under root, or -1.
  graph::NodeId find(graph::NodeId root) {
    std::vector<graph::NodeId> stack{root};
    while (!stack.empty()) {
      const graph::NodeId id = stack.back();
      stack.pop_back();
      if (id < 0 || seen_[static_cast<std::size_t>(id)]) continue;
      seen_[static_cast<std::size_t>(id)] = true;
      const graph::Node& n = g_.node(id);
      if (n.op == graph::Op::Const && !representable(n.value, precision_)) return id;
      stack.push_back(n.a);
      stack.push_back(n.b);
    }
    return -1;
  }

 private:
  const graph::Graph& g_;
  Precision precision_;
  std::vector<bool> seen_;
};

// The name of Jacobian column c (x, u, p, der(x), z) in the model's terms.
std::string column_name(const model::Model& m, const ModelFunctions& fns, int c) {
  if (c < fns.nx) return m.states[static_cast<std::size_t>(c)].name;
  if (c < fns.nx + fns.nu) return m.controls[static_cast<std::size_t>(c - fns.nx)].name;
  if (c < fns.nw()) return m.parameters[static_cast<std::size_t>(c - fns.nx - fns.nu)].name;
  if (c < fns.nw() + fns.nx) return "der(" + m.states[static_cast<std::size_t>(c - fns.nw())].name + ")";
  return m.algebraics[static_cast<std::size_t>(c - fns.nw() - fns.nx)].name;
}

std::string describe(long double value, Precision precision) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%Lg", value);
  if (!std::isfinite(value)) return std::string("the non-finite constant ") + buf;
  return std::string("the constant ") + buf + ", beyond the range of " + to_string(precision) + " precision";
}

}  // namespace

void check_constants(const model::Model& m, const ModelFunctions& fns, const std::vector<OutputGroupPlan>& plans,
                     Precision precision) {
  ConstantFinder finder(m.graph, precision);
  auto fail = [&](model::SourceLoc loc, const std::string& what, graph::NodeId bad, const std::string& hint) {
    throw model::ModelError(m.path, loc, what + " contains " + describe(m.graph.node(bad).value, precision) + hint);
  };
  auto check = [&](model::SourceLoc loc, graph::NodeId value, const std::vector<ModelFunctions::Entry>& jac,
                   int row) {
    if (const graph::NodeId bad = finder.find(value); bad >= 0)
      fail(loc, "this expression", bad,
           precision == Precision::Single ? "; scale the model or generate it in double precision" : "; scale the model");
    for (const ModelFunctions::Entry& e : jac) {
      if (e.row != row) continue;
      if (const graph::NodeId bad = finder.find(e.node); bad >= 0)
        fail(loc, "the derivative of this expression with respect to " + column_name(m, fns, e.col), bad,
             "; rewrite the expression so that its derivative stays finite too (e.g. 0^x: its derivative "
             "0^x log(0) is not)");
    }
  };
  for (int q = 0; q < fns.ny(); ++q)
    check(m.equations[static_cast<std::size_t>(fns.equation[static_cast<std::size_t>(q)])].loc,
          fns.values[static_cast<std::size_t>(q)], fns.jac, q);
  for (const OutputGroupPlan& plan : plans)
    for (int i = 0; i < plan.ny(); ++i)
      check(plan.group->loc, plan.group->values[static_cast<std::size_t>(i)], plan.jac, i);
}

}  // namespace irkgen::codegen
