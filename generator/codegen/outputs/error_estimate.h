// --error-estimate: the error at T. A method with an embedded pair
// (esdirk4) sums its local error estimates |h sum_j (b_j - b^_j) k_j|,
// filtered by the last stage's (I - h gamma df/dx)^-1, over the call's
// steps, per state, in units of atol + rtol |x(T)| (the errors' growth or
// damping between the steps is not modelled). The others estimate
// it by Richardson extrapolation
// (Hairer, Norsett and Wanner, Solving ODEs I, II.4): the same method from
// the same x0 in twice the steps, in a companion integrator generated beside
// the main one (prefix <prefix>companion_, no sensitivities, no outputs).
// With error C h^p,
//   x_h - x(T) ~ (x_h - x_{h/2}) / (1 - 2^-p),
// scaled by atol + rtol |x| and maximised over the states (and z), into
// mem->error_estimate; STATUS_INACCURATE when it exceeds 1.
//
// Why twice the steps: half as many (half the cost) failed where the main
// integration was fine, or was far from the asymptotic regime; on the stiff
// suite of docs/ROBUSTNESS.md 56 % of the runs were within a factor of 10 of
// the true error with N/2, 97 % with 2N. Why not an embedded formula from the
// step's own stages: they are accurate to the stage order s only, so any
// combination of them estimates the error of a method of order at most s+1
// (on the crane in 30 gl4 steps: 353 in units of atol + rtol |x| against a
// true error of 1e-9 of that unit).
#pragma once

#include <string>
#include <vector>

#include "codegen/context/emit_context.h"
#include "codegen/context/options.h"
#include "codegen/print/code_writer.h"
#include "codegen/step/step_code.h"

namespace irkgen::codegen {

// The memory member holding the companion's memory struct (the budgets
// count the companion's own members instead).
constexpr const char* kCompanionMember = "companion";

// The companion integrator's options; its step count is companion_steps.
Options companion_options(const Options& main);
int companion_steps(int steps);

void add_error_estimate_memory(const EmitContext& ctx, std::vector<MemoryMember>& memory);
// STATUS_INACCURATE's line, ATOL, RTOL and the extrapolation's divisor.
void emit_error_estimate_macros(const EmitContext& ctx, CodeWriter& out);
// Locals of P_integrate; mem->error_estimate = 0 at the start of every call
// (before its inputs are checked); the companion's call before the first step
// (x0 and z0 still the caller's); the estimate after the last.
void emit_error_estimate_declarations(const EmitContext& ctx, CodeWriter& out);
void emit_error_estimate_reset(const EmitContext& ctx, CodeWriter& out);
void emit_error_estimate_start(const EmitContext& ctx, CodeWriter& out);
// The step's local estimate added to the sums (embedded pairs; after the
// step's advance, while mem->k holds its stages).
void emit_error_estimate_step(const EmitContext& ctx, CodeWriter& out);
void emit_error_estimate_finish(const EmitContext& ctx, CodeWriter& out);
// What P_integrate returns after the last step: STATUS_OK, or with the
// estimate STATUS_INACCURATE when it exceeds 1.
std::string final_status(const EmitContext& ctx);

}  // namespace irkgen::codegen
