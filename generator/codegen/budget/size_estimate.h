// Size limits: fully unrolled code grows with the cube of the stage unknowns
// per step (the LU factorisation) and with their square times the
// sensitivity directions (the IFT solves), so generation refuses, with the
// figure and the option that raises the limit, instead of printing
// megabytes nobody can compile or flash.
#pragma once

#include <vector>

#include "codegen/adjoint/hessian.h"
#include "codegen/budget/budget.h"
#include "codegen/context/emit_context.h"
#include "codegen/linalg/newton_blocks.h"
#include "codegen/outputs/continuous_output.h"

namespace irkgen::codegen {

// --max-unknowns bounds the largest block of the Newton matrix factorised
// at run time, after structure analysis (newton_blocks.h). Before any
// analysis, a block's unknowns are at most STAGES * (NX + NZ) (NX + NZ for a
// diagonally implicit method, whose blocks are one stage's); above
// kUnanalysedFactor times the limit the analysis, quadratic in them, is not
// worth starting (a 4096-state model with gl8 took 49 s to be refused after it).
constexpr long kUnanalysedFactor = 4;
// Both throw std::invalid_argument with the figure and the option that raises the limit.
void check_unknowns(const model::Model& model, const methods::Tableau& tableau, const Options& options);
void check_largest_block(const methods::Tableau& tableau, const NewtonStructure& newton, const Options& options);

// What the emitters will print and one call will execute (budget.h);
// `newton` is null for explicit methods, `hessian` without --hessian.
CodeEstimate estimate_code(const EmitContext& ctx, const NewtonStructure* newton,
                           const std::vector<OutputGroupPlan>& plans, const HessianCode* hessian);

}  // namespace irkgen::codegen
