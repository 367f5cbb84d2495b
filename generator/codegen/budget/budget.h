// Budgets (irkgen --report): what an integrator will cost on its target,
// known before it is generated: its source, flash per core and precision,
// the RAM of its memory struct, its worst-case stack and its floating-point
// work per call, all from the estimate that --max-code-kb checks
// (codegen/budget/size_estimate.h) and the memory layout the emitters use.
#pragma once

#include <string>
#include <vector>

#include "codegen/context/options.h"
#include "codegen/step/step_code.h"

namespace irkgen::codegen {

// What the emitters will print and what one call will execute, counted
// before printing from the model functions, the Newton matrix, its
// factorisation and solves, the sensitivity solves and the output tables:
// the base of --max-code-kb and of the budgets below. estimate_code
// (size_estimate.h) counts it.
struct CodeEstimate {
  long source_bytes = 0;   // the generated header and source
  long printed_terms = 0;  // arithmetic statements and multiply-add terms in the source
  long printed_pivoting = 0;  // pivot comparisons and row-exchange entries in the source
  long flops_per_call = 0;    // + - * / and math functions one call executes (a multiply-add is two)
  // ... on the worst path: every step of an implicit method with all its
  // recoveries, a DAE's consistency with all its iterations (--worst-path)
  long worst_flops_per_call = 0;
  long worst_math_calls_per_call = 0;  // ... of them math-function calls (sin, exp, sqrt, ...)
};

struct Budget {
  CodeEstimate code;
  std::vector<MemoryMember> memory;  // <prefix>memory, in order
  int nk = 0;                        // STAGES * (NX + NZ)
  long steps = 0;                    // steps per call, the error estimate's companion's included
};

// Estimated cycles (qemu/cycles.py's timings) per floating-point operation
// other than a math-function call, per math-function call and per step, on
// the worst path of a call.
struct CycleCost {
  double per_flop, per_math_call, per_step;
};

// The Cortex-M cores of boards/, by how they do floating point.
enum class Fpu { None, Single, Double };
struct Core {
  const char* name;    // "Cortex-M4F"
  const char* macro;   // "CORTEX_M4F", for <PREFIX>WORST_CYCLES_<macro>
  const char* boards;  // boards/ folders with this core
  Fpu fpu;
  CycleCost single, dbl;  // double without a double-precision FPU is soft float
};
const std::vector<Core>& cores();

// sizeof(<prefix>memory) under the ARM EABI and x86-64 (int 4, real 4 or 8
// bytes, each aligned to its size).
long memory_bytes(const Budget& budget, Precision precision);
// The documented bound on <prefix>integrate's stack (docs/TARGETS.md):
// 1024 + 48 * NK * sizeof(real) bytes.
long stack_bound(const Budget& budget, Precision precision);
// The integrator's text (code and constant tables) from arm-none-eabi-gcc -O2.
long flash_bytes(const Budget& budget, const Core& core, Precision precision);
// The bound on one call's estimated cycles on its worst path (--worst-path:
// every step with all its recoveries, a DAE's consistency with all its
// iterations, the error estimate's companion included), from the worst
// path's operations (CodeEstimate) and the core's CycleCost.
long worst_cycles(const Budget& budget, const Core& core, Precision precision);

// The --report table: one line per figure, single and double precision side
// by side; `what` names the integrator ("crane, gl4, 4 steps ...").
std::string format_report(const Budget& budget, const std::string& what, const Options& options);

}  // namespace irkgen::codegen
