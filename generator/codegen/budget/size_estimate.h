// Size limits: fully unrolled code grows with the cube of the stage unknowns
// per step (the LU factorisation) and with their square times the
// sensitivity directions (the IFT solves), so generation refuses, with the
// figure and the option that raises the limit, instead of printing
// megabytes nobody can compile or flash.
#pragma once

#include <vector>

#include "codegen/budget/budget.h"
#include "codegen/context/emit_context.h"
#include "codegen/linalg/newton_blocks.h"
#include "codegen/outputs/continuous_output.h"

namespace irkgen::codegen {

// STAGES * (NX + NZ) of a method on a model: checked before any analysis.
// Throws std::invalid_argument above options.max_unknowns.
void check_unknowns(const model::Model& model, const methods::Tableau& tableau, const Options& options);

// What the emitters will print and one call will execute (budget.h);
// `newton` is null for explicit methods.
CodeEstimate estimate_code(const EmitContext& ctx, const NewtonStructure* newton,
                           const std::vector<OutputGroupPlan>& plans);

}  // namespace irkgen::codegen
