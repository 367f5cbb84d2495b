#include "codegen/linalg/reciprocal_check.h"

#include <string>
#include <vector>

namespace irkgen::codegen {

void emit_reciprocal_check(const CPrinter& pr, int m, CodeWriter& out) {
  std::vector<std::string> reciprocals;
  for (int k = 0; k < m; ++k) reciprocals.push_back("dinv[" + std::to_string(k) + "]");
  out.comment("a NaN pivot, or one whose reciprocal overflows");
  out.block("if (" + pr.nonfinite_condition(reciprocals) + ") return " + pr.macro("STATUS_SINGULAR") + ";");
}

}  // namespace irkgen::codegen
