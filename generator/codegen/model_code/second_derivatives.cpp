#include "codegen/model_code/second_derivatives.h"

#include <set>
#include <utility>

#include "codegen/print/straight_line.h"
#include "graph/derivative.h"

namespace irkgen::codegen {

SecondDerivatives second_derivatives(model::Model& m, const std::vector<ModelFunctions::Entry>& jac) {
  SecondDerivatives d2;
  const std::vector<graph::NodeId> vars = jacobian_columns(m);
  std::set<std::pair<int, int>> nonzero;  // (row, column) of jac
  for (const ModelFunctions::Entry& e : jac) nonzero.insert({e.row, e.col});
  std::vector<bool> read(vars.size(), false);
  for (const ModelFunctions::Entry& e : jac) {
    if (e.constant) continue;  // its derivatives vanish
    // d/d col_b of d value/d col_a for b <= a; a column the row does not
    // read has a zero first derivative, so its mixed ones vanish too.
    for (int b = 0; b <= e.col; ++b) {
      if (!nonzero.count({e.row, b})) continue;
      const graph::NodeId node = graph::differentiate(m.graph, e.node, vars[static_cast<std::size_t>(b)]);
      if (m.graph.is_zero(node)) continue;
      const bool constant = m.graph.is_constant(node);
      d2.entries.push_back({e.row, e.col, b, node, constant, constant ? m.graph.node(node).value : 0,
                            constant ? -1 : d2.varying++});
      read[static_cast<std::size_t>(e.col)] = read[static_cast<std::size_t>(b)] = true;
    }
  }
  for (std::size_t c = 0; c < read.size(); ++c)
    if (read[c]) d2.columns.push_back(static_cast<int>(c));
  return d2;
}

std::string second_derivatives_function(const ModelFunctions& fns, const CPrinter& pr) {
  return pr.name(fns.ode_form ? "ode_hess" : "dae_hess");
}

void emit_second_derivatives_function(const model::Model& m, const ModelFunctions& fns, const SecondDerivatives& d2,
                                      const CPrinter& pr, CodeWriter& out) {
  emit_second_derivatives_function(m, d2, model_function_inputs(fns, false), second_derivatives_function(fns, pr),
                                   fns.ode_form ? "f(t, x, u, p)" : "the model's rows", pr, out);
}

void emit_second_derivatives_function(const model::Model& m, const SecondDerivatives& d2,
                                      const std::vector<FunctionInput>& inputs, const std::string& name,
                                      const std::string& of, const CPrinter& pr, CodeWriter& out) {
  std::vector<Assignment> outputs;
  std::string layout;
  for (const SecondDerivatives::Entry& e : d2.entries)
    if (!e.constant) {
      outputs.push_back({element("hess", e.slot), e.node});
      layout += " " + std::to_string(e.slot) + ":(" + std::to_string(e.row) + "," + std::to_string(e.a) + "," +
                std::to_string(e.b) + ")";
    }
  if (outputs.empty()) return;
  out.comment("--hessian: the varying second derivatives of " + of +
              ", d^2 value_q/d col_a d col_b (a >= b, columns of (x, u, p, xdot, z)), slot:(q,a,b):" + layout + ".");
  emit_function(m, pr, inputs, "static void " + function_signature(pr, inputs, name, pr.real() + "* hess"), outputs,
                out);
}

long second_derivative_operations(const graph::Graph& g, const SecondDerivatives& d2) {
  std::vector<bool> used(g.size(), false);
  for (const SecondDerivatives::Entry& e : d2.entries)
    if (!e.constant) used[static_cast<std::size_t>(e.node)] = true;
  return operations(g, used);
}

}  // namespace irkgen::codegen
