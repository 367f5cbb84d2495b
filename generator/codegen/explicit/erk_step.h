// Explicit Runge-Kutta step; sensitivities are the exact derivative of the
// scheme: the variational equations integrated with the same tableau
// (thesis 3.3).
#pragma once

#include <vector>

#include "codegen/context/emit_context.h"
#include "codegen/step/step_code.h"

namespace irkgen::codegen {

StepCode emit_erk(const EmitContext& ctx);
// Its memory struct's members (StepCode::memory).
std::vector<MemoryMember> erk_memory(const EmitContext& ctx);

}  // namespace irkgen::codegen
