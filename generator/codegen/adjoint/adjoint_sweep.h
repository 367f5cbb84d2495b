// The discrete adjoint of a call (--sens adjoint, thesis 3.4): the forward
// pass is that of --sens none and keeps each step's x_n and converged
// stages K; after the last step a backward sweep over the steps propagates
// the seed lambda of x(T),
//   lambda_n^T = lambda_{n+1}^T dx_{n+1}/dx_n,
//   adj_(u,p) += lambda_{n+1}^T dx_{n+1}/d(u,p),
// which ends with mem->adj = lambda^T dx(T)/d(x0, u, p). It is the exact
// derivative of what the forward pass computes at its converged stages, the
// quantity the IFT forward sensitivities compute, for one transposed solve
// per step instead of NW solves.
//
// An implicit step differentiates F(K; x_n, u, p) = 0 (thesis eq. 3.7):
// dK/dw = -M^-1 dF/dw with M = dF/dK at the converged stages, so
//   M^T mu = h (b (x) lambda),  lambda -= (dF/dx_n)^T mu,  adj_(u,p) -= (dF/d(u,p))^T mu.
// Its forward pass factorises M at each step's converged stages, as IFT-R
// does for the next step's Newton iterations (EmitContext::
// factorises_converged_stages), and keeps those factors and the stage
// Jacobians: the sweep solves with them (transposed_solve.h) and factorises
// nothing. An explicit step keeps x_n and its stages and is differentiated
// stage by stage in reverse:
//   kbar_i = h b_i lambda + sum_{j>i} h a_ji sigma_j,  sigma_i = df/dx(X_i)^T kbar_i,
//   adj_(u,p) += df/d(u,p)(X_i)^T kbar_i,  and lambda += sum_i sigma_i.
#pragma once

#include <vector>

#include "codegen/adjoint/hessian.h"
#include "codegen/context/emit_context.h"
#include "codegen/linalg/newton_blocks.h"
#include "codegen/outputs/continuous_output.h"
#include "codegen/print/code_writer.h"
#include "codegen/step/step_code.h"

namespace irkgen::codegen {

// mem->lambda (the seed), mem->adj (the result) and what the forward pass
// keeps for the sweep (with --hessian, `hessian`'s too); `newton` is null for
// explicit methods, `hessian` without --hessian.
void add_adjoint_memory(const EmitContext& ctx, const NewtonStructure* newton, const ContinuousOutput& outputs,
                        const HessianCode* hessian, std::vector<MemoryMember>& memory);

// The values (reals and ints) the forward pass keeps for the sweep, over
// all steps.
long adjoint_kept_values(const EmitContext& ctx, const NewtonStructure* newton, const HessianCode* hessian);

// The adjoint's part of a step (StepCode): its memory, P_adjoint_step and
// P_adjoint (the sweep) among the functions, its call after the loop, and
// the statements that keep what the sweep reads: an explicit method's x_n before the step's solve and
// its stages K after its advance, or after it an implicit method's factors of
// M and stage Jacobians.
// The output groups' seeds enter the sweep at their points' steps
// (ContinuousOutput::emit_adjoint_points). With --hessian the step also
// keeps what HessianCode reads, and the sweep adds its terms into mem->hess.
void add_adjoint(const EmitContext& ctx, const NewtonStructure* newton, const ContinuousOutput& outputs,
                 const HessianCode* hessian, StepCode& step);

}  // namespace irkgen::codegen
