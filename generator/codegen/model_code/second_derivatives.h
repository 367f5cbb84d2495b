// The model's second derivatives, for --hessian (adjoint/hessian.h).
//
// Row q's nonzero d^2 value_q / d col_a d col_b, a >= b, over the Jacobian's
// columns (x, u, p, der(x), z): each is the derivative of a Jacobian entry
// on the same graph, so it shares its subexpressions and simplifies like it,
// and one that simplifies to 0 is a structural zero. Most models have few:
// the crane's are those of its cable's angle equation.
#pragma once

#include <string>
#include <vector>

#include "codegen/model_code/model_functions.h"

namespace irkgen::codegen {

struct SecondDerivatives {
  // A nonzero; constant ones are folded into the code that uses them, the
  // others are computed into an array at `slot`.
  struct Entry {
    int row, a, b;  // columns a >= b
    graph::NodeId node;
    bool constant;
    long double value;  // constant entries
    int slot;           // varying entries: index in the computed array, else -1
  };
  std::vector<Entry> entries;  // by row, then a, then b
  int varying = 0;             // entries with a slot
  std::vector<int> columns;    // the columns some entry differentiates, ascending
};

// Of the Jacobian entries `jac` (the model's, ModelFunctions::jac, or an
// output group's), by row.
SecondDerivatives second_derivatives(model::Model& m, const std::vector<ModelFunctions::Entry>& jac);

// "P_ode_hess" or "P_dae_hess" of the model's: the varying entries at a point, hess[slot],
// with the arguments of the model's form.
std::string second_derivatives_function(const ModelFunctions& fns, const CPrinter& printer);
void emit_second_derivatives_function(const model::Model& m, const ModelFunctions& fns, const SecondDerivatives& d2,
                                      const CPrinter& printer, CodeWriter& out);
// The same for any function of the model's inputs (an output group's):
// static void NAME(inputs..., real* hess), its comment naming what `of` is.
void emit_second_derivatives_function(const model::Model& m, const SecondDerivatives& d2,
                                      const std::vector<FunctionInput>& inputs, const std::string& name,
                                      const std::string& of, const CPrinter& printer, CodeWriter& out);

// Operations of that function's program.
long second_derivative_operations(const graph::Graph& g, const SecondDerivatives& d2);

}  // namespace irkgen::codegen
