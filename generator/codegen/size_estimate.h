// Size limits: fully unrolled code grows with the cube of the stage unknowns
// per step (the LU factorisation) and with their square times the
// sensitivity directions (the IFT solves), so generation refuses, with the
// figure and the option that raises the limit, instead of printing
// megabytes nobody can compile or flash.
#pragma once

#include <vector>

#include "codegen/continuous_output.h"
#include "codegen/emit_context.h"
#include "codegen/newton_blocks.h"

namespace irkgen::codegen {

// STAGES * (NX + NZ) of a method on a model: checked before any analysis.
// Throws std::invalid_argument above options.max_unknowns.
void check_unknowns(const model::Model& model, const methods::Tableau& tableau, const Options& options);

// What the emitters will print and what one call will execute, counted
// before printing from the model functions, the Newton matrix, its
// factorisation and solves, the sensitivity solves and the output tables:
// the base of --max-code-kb and of --report (codegen/budget.h).
struct CodeEstimate {
  long source_bytes = 0;   // the generated header and source
  long printed_terms = 0;  // arithmetic statements and multiply-add terms in the source
  long printed_pivoting = 0;  // pivot comparisons and row-exchange entries in the source
  long flops_per_call = 0;    // + - * / and math functions one call executes (a multiply-add is two)
};

// `newton` is null for explicit methods.
CodeEstimate estimate_code(const EmitContext& ctx, const NewtonStructure* newton,
                           const std::vector<OutputGroupPlan>& plans);


}  // namespace irkgen::codegen
