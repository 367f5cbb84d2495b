#include "codegen/budget/budget.h"

#include <cstdio>

namespace irkgen::codegen {
namespace {

long real_size(Precision precision) { return precision == Precision::Single ? 4 : 8; }

// Bytes of Thumb-2 text per printed arithmetic term (loads, the operation,
// a store) and per pivot comparison or row-exchange entry (branches and
// moves), and a fixed part (the step loop, the checks, the calls): fitted to
// arm-none-eabi-gcc 12.2 -O2 on the calibration configurations of
// tests/contract/budget.py (which prints the fit with --calibrate; the
// deviation was at most 1.33x before the eliminated rows of issue 14, up to
// 1.6x low since on the crane's radau5 (and the chain's gl2 until its
// sensitivity directions went into loops); a refit traded that for 2x high
// on the checked implicit models), checked by it on other ones. Without a
// matching FPU every operation is a call to a libgcc helper.
struct TextCost {
  double per_term, per_pivoting, fixed;
};

TextCost text_cost(Fpu fpu, Precision precision) {
  if (precision == Precision::Single) return fpu == Fpu::None ? TextCost{16.5, 80, 750} : TextCost{13, 70, 750};
  return fpu == Fpu::Double ? TextCost{14.5, 40, 1250} : TextCost{24.5, 150, 1500};
}

std::string row(const std::string& label, long single, long dbl, const std::string& note) {
  char text[200];
  std::snprintf(text, sizeof text, "  %-26s %10ld %10ld   %s\n", label.c_str(), single, dbl, note.c_str());
  return text;
}

}  // namespace

// The worst path's cycle costs: fitted by bench/worst_case.py --fit to the
// estimated cycles of the --worst-path firmware of tests/qemu (crane gl4 and
// radau5, pendulum radau5, chain of 4 masses gl4, Van der Pol gl2; 4 steps)
// on each board, the least costs that bound every one of them, times 1.25 so
// that a model unlike them still fits (docs/TARGETS.md, "Worst case per
// call"). Double precision on a core without a double-precision FPU is the
// Cortex-M3's soft float: cycles.py charges them the same integer timings.
constexpr CycleCost kSoftDouble{95.3, 500, 12500};

const std::vector<Core>& cores() {
  static const std::vector<Core> list = {
      {"Cortex-M3", "CORTEX_M3", "mps2-an385", Fpu::None, {57.1, 250, 1250}, kSoftDouble},
      {"Cortex-M4F", "CORTEX_M4F", "mps2-an386, netduinoplus2", Fpu::Single, {3.57, 0, 375}, kSoftDouble},
      {"Cortex-M33", "CORTEX_M33", "mps2-an505", Fpu::Single, {3.61, 0, 375}, kSoftDouble},
      {"Cortex-M7", "CORTEX_M7", "mps2-an500", Fpu::Double, {2.61, 0, 375}, {3.05, 0, 1250}},
      {"Cortex-M55", "CORTEX_M55", "mps3-an547", Fpu::Double, {3.27, 125, 375}, {17.1, 0, 375}},
  };
  return list;
}

long worst_cycles(const Budget& budget, const Core& core, Precision precision) {
  const CycleCost& c = precision == Precision::Single ? core.single : core.dbl;
  const CodeEstimate& e = budget.code;
  return static_cast<long>(c.per_flop * static_cast<double>(e.worst_flops_per_call - e.worst_math_calls_per_call) +
                           c.per_math_call * static_cast<double>(e.worst_math_calls_per_call) +
                           c.per_step * static_cast<double>(budget.steps));
}

long memory_bytes(const Budget& budget, Precision precision) {
  const long real = real_size(precision);
  long bytes = 0;
  for (const MemoryMember& m : budget.memory) {
    const long align = m.type == "real" ? real : 4;  // int and long: 32 bits on Cortex-M
    bytes = (bytes + align - 1) / align * align + m.size * align;
  }
  return (bytes + real - 1) / real * real;
}

long stack_bound(const Budget& budget, Precision precision) { return 1024 + 48L * budget.nk * real_size(precision); }

long flash_bytes(const Budget& budget, const Core& core, Precision precision) {
  const TextCost c = text_cost(core.fpu, precision);
  return static_cast<long>(c.fixed + c.per_term * static_cast<double>(budget.code.printed_terms) +
                           c.per_pivoting * static_cast<double>(budget.code.printed_pivoting));
}

std::string format_report(const Budget& budget, const std::string& what, const Options& options) {
  const CodeEstimate& e = budget.code;
  std::string out = "irkgen --report: " + what + "\n" +
                    "Estimates before generation (docs/TARGETS.md, \"Budgets\"); bytes unless said otherwise.\n";
  out += "  source                 " + std::to_string(e.source_bytes) + " (header and source; --max-code-kb " +
         std::to_string(options.max_code_kb) + " refuses above " + std::to_string(options.max_code_kb * 1024) +
         ")\n";
  out += "  floating point         " + std::to_string(e.flops_per_call) + " operations per call, " +
         std::to_string(e.flops_per_call / options.steps) +
         " per step (+ - * / and math functions; a multiply-add counts 2)\n";
  out += "  worst path             " + std::to_string(e.worst_flops_per_call) + " operations per call, " +
         std::to_string(e.worst_math_calls_per_call) +
         " of them math-function calls (every step with all --newton-recover recoveries, a DAE with all --alg-init "
         "consistency iterations)\n";
  out += "  unrolled code          " + std::to_string(e.printed_terms) + " arithmetic terms, " +
         std::to_string(e.printed_pivoting) + " pivot comparisons and row-exchange entries (what flash grows with)\n";
  char header[80];
  std::snprintf(header, sizeof header, "  %-26s %10s %10s\n", "", "single", "double");
  out += header;
  out += row("RAM, memory struct", memory_bytes(budget, Precision::Single), memory_bytes(budget, Precision::Double),
             "per instance (<prefix>memory)");
  out += row("stack, bound", stack_bound(budget, Precision::Single), stack_bound(budget, Precision::Double),
             "1024 + 48 NK sizeof(real), NK = " + std::to_string(budget.nk));
  for (const Core& core : cores())
    out += row("worst cycles, " + std::string(core.name), worst_cycles(budget, core, Precision::Single),
               worst_cycles(budget, core, Precision::Double),
               core.fpu == Fpu::None     ? "estimated, the worst path; soft float"
               : core.fpu == Fpu::Single ? "estimated, the worst path (double: soft float)"
                                         : "estimated, the worst path");
  for (const Core& core : cores())
    out += row("flash, " + std::string(core.name), flash_bytes(budget, core, Precision::Single),
               flash_bytes(budget, core, Precision::Double),
               std::string(core.boards) + (core.fpu == Fpu::None     ? ": no FPU"
                                           : core.fpu == Fpu::Single ? ": single-precision FPU"
                                                                     : ": double-precision FPU"));
  return out;
}

}  // namespace irkgen::codegen
