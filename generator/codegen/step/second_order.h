// One second-order term of a Hessian, as straight-line C: with V the
// derivatives of a function's arguments (its Jacobian columns) along the
// directions w and S = sum_rows weight_row d^2 value_row/d col^2,
//   hess[w1*(w1+1)/2 + w2] += (V^T S V)[w1][w2]   for w2 <= w1,
// as S's distinct entries, P = S V and V^T P, unrolled over S's nonzeros and
// V's structural zeros, the lower triangle only. The adjoint's stage and
// end-point terms (adjoint/hessian.h) and the output groups' seeds
// (outputs/continuous_output.h) print through it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "codegen/context/emit_context.h"
#include "codegen/model_code/second_derivatives.h"
#include "codegen/print/code_writer.h"

namespace irkgen::codegen {

// The term of `entries`, in a block of its own: weight_row is the C
// expression weight(row) times the number coefficient(row); d^2 value's
// varying entry at slot is second(slot); dV_column/dw_w is derivative(column,
// w), "1", or "" for a structural zero. Returns the multiply-add terms printed.
long emit_second_order_term(const EmitContext& ctx, const std::vector<SecondDerivatives::Entry>& entries,
                            const std::function<long double(int)>& coefficient,
                            const std::function<std::string(int)>& weight,
                            const std::function<std::string(int, int)>& derivative,
                            const std::function<std::string(int)>& second, const std::string& hess, CodeWriter& out);

}  // namespace irkgen::codegen
