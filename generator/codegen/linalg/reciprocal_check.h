// The check every run-time factorisation (LU, QR) ends with.
#pragma once

#include "codegen/print/c_printer.h"
#include "codegen/print/code_writer.h"

namespace irkgen::codegen {

// The line that ends a factorisation with STATUS_SINGULAR when one of
// dinv[0..m-1] is infinite or NaN. The zero tests before each division stay
// exact under -ffast-math, NaN tests do not: this one reads the bits.
void emit_reciprocal_check(const CPrinter& pr, int m, CodeWriter& out);

}  // namespace irkgen::codegen
