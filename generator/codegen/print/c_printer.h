// The one place that knows how generated C spells things: the real type,
// floating-point literals, math functions and the symbol prefix. Switching
// precision or prefix changes all of them together.
#pragma once

#include <string>
#include <vector>

#include "graph/graph.h"

namespace irkgen::codegen {

enum class Precision { Double, Single };

class CPrinter {
 public:
  CPrinter(std::string prefix, Precision precision);

  Precision precision() const { return precision_; }
  // "crane_" -> "crane_integrate"
  std::string name(const std::string& base) const { return prefix_ + base; }
  // "crane_" -> "CRANE_NX"
  std::string macro(const std::string& base) const { return macro_prefix_ + base; }
  std::string real() const { return name("real"); }
  const char* c_type() const { return precision_ == Precision::Double ? "double" : "float"; }

  // A literal of the real type that reads back to the same value: %.17g
  // (double) or %.9g with an f suffix (float); always with a '.' or exponent.
  std::string literal(long double value) const;
  // The literal as an operand of * or -: parenthesised when negative.
  std::string operand(long double value) const;

  // Overridable math macro for a graph function, e.g. CRANE_SIN, and the
  // function it maps to by default (sin or sinf).
  std::string math_macro(graph::Op op) const;
  std::string math_function(graph::Op op) const;
  // Ops that need a libm function (every unary/binary function but the
  // ones printed as operators or ternaries).
  static bool needs_libm(graph::Op op);
  // The #ifndef/#define block and, in single precision, the declarations
  // that newlib and glibc hide under -std=c89, for the ops given.
  std::string math_preamble(const std::vector<graph::Op>& ops) const;

  // "P_SEPARATE", which the parts of a split function carry
  // (codegen/print/function_split.h), and its definition: gcc's noipa attribute.
  // Parts are split for the compilers; without it gcc's interprocedural
  // analyses let a caller keep values in registers across the calls, and its
  // register allocation takes half again as long on the dense 40-unknown case.
  std::string separate() const { return macro("SEPARATE"); }
  std::string separate_definition() const;

  // The definition of the static function P_nonfinite(v): 1 when v is
  // infinite or NaN, read from its bytes so that flags assuming finite
  // values (-ffinite-math-only, -ffast-math, -Ofast) cannot fold it away.
  std::string nonfinite_function() const;
  // A C condition true exactly when one of the values is infinite or NaN
  // (over several lines, continuation lines indented by four spaces):
  // one test of their sum (non-finite if any value is, in any order of
  // summation) and, only when that fires, one per value, since a sum of
  // huge finite values may overflow.
  std::string nonfinite_condition(const std::vector<std::string>& values) const;

 private:
  std::string prefix_;
  std::string macro_prefix_;
  Precision precision_;
};

}  // namespace irkgen::codegen
