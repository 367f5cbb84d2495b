// Straight-line Householder QR (thesis 2.4.2 and C.2, ExportHouseholderQR)
// and its reuse solve, specialised to a structural pattern: the alternative
// to the pivoted LU of lu.h for the Newton matrix (--linear-solver qr).
//
// No pivoting: the reflector of column k acts on the rows that may be
// nonzero there at step k, and every column it touches takes their union.
#pragma once

#include <string>
#include <vector>

#include "codegen/print/c_printer.h"
#include "codegen/print/code_writer.h"
#include "graph/pattern.h"

namespace irkgen::codegen {

using graph::Pattern;

struct QrPlan {
  int m = 0;
  // Positions the factorisation reads or writes; the caller stores the
  // matrix there, with explicit zeros where its own pattern has none.
  Pattern fill;
  std::vector<std::vector<int>> reflected;  // per column k: rows i > k its reflector reaches
  long flops = 0;  // multiply-adds in the factorisation, for its comment
};

// Throws std::runtime_error if a column is structurally zero at or below
// its diagonal (the matrix is structurally singular).
QrPlan plan_qr(const Pattern& matrix);

bool same_structure(const QrPlan& a, const QrPlan& b);

// static int NAME(real* a, real* dinv): a is m x m row-major, overwritten by
// R strictly above the diagonal, the reflectors I - tau v v^T (v_k = 1)
// below it and tau on it; dinv[i] = 1/R(i,i). Returns
// <PREFIX>STATUS_SINGULAR without dividing when a column's norm at step k is
// zero (or NaN). Needs the SQRT macro of the math preamble.
void emit_qr_factorize(const QrPlan& plan, const CPrinter& pr, const std::string& name, const std::string& used_by,
                       CodeWriter& out);

// A C block (in braces) that solves A x = b in place with the factors in
// lu[lu_offset...] and dinv[row_offset...]: row i of the factors is
// b[labels[i]], in and out.
void emit_qr_solve(const QrPlan& plan, int lu_offset, int row_offset, const std::vector<int>& labels,
                   const CPrinter& pr, CodeWriter& out);

// The same factors' solve of A^T x = b (the adjoint's): R^T y = b by
// forward substitution, then x = Q y, the reflectors in reverse order.
void emit_qr_transposed_solve(const QrPlan& plan, int lu_offset, int row_offset, const std::vector<int>& labels,
                              const CPrinter& pr, CodeWriter& out);

}  // namespace irkgen::codegen
