// What one call of an integrator executes, counted before it is printed:
// its floating-point operations and math-function calls, on the path a
// call takes without recoveries and on the worst path (--worst-path: every
// step with all its recoveries, a DAE's consistency with all its iterations).
#pragma once

#include "codegen/budget/pieces.h"
#include "codegen/context/emit_context.h"
#include "codegen/linalg/newton_blocks.h"

namespace irkgen::codegen {

// What one evaluation of each of the model's programs costs, in the unit executed() counts.
struct Programs {
  long values, jacobian, algebraic_iteration, algebraic_jacobian;
};

struct Executed {
  long nominal = 0, worst = 0;
};

// Entries of a pattern.
long filled(const Pattern& fill);
// Multiply-adds of the stage states X_i = x_n + h sum_j a_ij k_j of every stage.
long stage_state_terms(const EmitContext& ctx);

// In floating-point operations with `linear_algebra` 1 and the model's
// programs at their operations, or in math-function calls with
// `linear_algebra` 0 and the programs at their calls; `newton` is null for
// explicit methods, `output_flops` the output groups' operations per call.
Executed executed(const EmitContext& ctx, const NewtonStructure* newton, const Pieces& p, const Programs& programs,
                  long linear_algebra, long output_flops);

}  // namespace irkgen::codegen
