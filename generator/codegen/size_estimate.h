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

// The generated header's and source's size in bytes, estimated from what the emitters
// will print (statement counts of the model functions, the Newton matrix,
// its factorisation and solves, the sensitivity solves, the output tables)
// before printing it. `newton` is null for explicit methods.
long estimate_source_bytes(const EmitContext& ctx, const NewtonStructure* newton,
                           const std::vector<OutputGroupPlan>& plans);

// Throws std::invalid_argument if the estimate exceeds options.max_code_kb.
void check_code_size(long estimated_bytes, const Options& options);

}  // namespace irkgen::codegen
