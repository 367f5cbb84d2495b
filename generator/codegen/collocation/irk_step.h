// Collocation step (Gauss-Legendre, Radau IIA) with fixed Newton iterations
// (thesis Alg. 2.4), the bounded recovery and the sensitivity schemes of
// irk_sensitivities.h (IFT-R by default, thesis 3.1.1).
#pragma once

#include <vector>

#include "codegen/context/emit_context.h"
#include "codegen/linalg/newton_blocks.h"
#include "codegen/step/algebraic.h"
#include "codegen/step/step_code.h"

namespace irkgen::codegen {

StepCode emit_irk(const EmitContext& ctx, const NewtonStructure& newton);
// Its memory struct's members (StepCode::memory); `algebraic` is null for ODEs.
std::vector<MemoryMember> irk_memory(const EmitContext& ctx, const NewtonStructure& newton,
                                     const AlgebraicSystem* algebraic);

}  // namespace irkgen::codegen
