// Straight-line Gaussian elimination with partial pivoting (thesis Alg. 2.2)
// and the reuse solve (Alg. 2.5), specialised to a structural pattern.
//
// Row exchanges are decided at run time, so the symbolic factorisation
// assumes any candidate row may become the pivot row: at column k, every row
// that may hold a nonzero there takes the union of the candidates' patterns.
// The result is a superset of every pattern the numeric factorisation can
// produce, whatever pivots it picks.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "codegen/print/c_printer.h"
#include "codegen/print/code_writer.h"
#include "graph/pattern.h"

namespace irkgen::codegen {

using graph::Pattern;

struct LuPlan {
  int m = 0;
  // Positions the factorisation reads or writes. The caller must store the
  // matrix there, with explicit zeros where its own pattern has none.
  Pattern fill;
  std::vector<std::vector<int>> candidates;  // per column: rows the pivot may come from
  long flops = 0;  // multiply-adds in the factorisation, for its comment
};

// Throws std::runtime_error if a column has no candidate pivot at all
// (the matrix is structurally singular).
LuPlan plan_lu(const Pattern& matrix);

// The earlier columns t < min(i, j) whose L(i, t) U(t, j) the factorisation
// subtracts from entry (i, j) of the plan's pattern, in order.
std::vector<int> crout_terms(const LuPlan& plan, int i, int j);

// Greedy minimum degree on the symmetric pattern P + P^T (its elimination
// graph; ties to the lowest index): order[k] is the row and column of P that
// goes k-th, an order whose factors fill less.
std::vector<int> minimum_degree(const Pattern& p);
// Greedy Markowitz order with diagonal pivots on the unsymmetric pattern:
// next the unknown v whose (row count - 1) x (column count - 1) in the
// partly eliminated pattern is least (ties to the lowest index), filling as
// eliminating v would. Unlike minimum_degree it sees that a column with few
// entries is cheap to eliminate however full its row is, e.g. an algebraic
// state of one stage (thesis 4.1.3: dG/dZ is block diagonal over the stages).
std::vector<int> markowitz_order(const Pattern& p);
// minimum_degree or markowitz_order, whichever plans the factorisation of
// fewer multiply-adds (minimum_degree on a tie).
std::vector<int> fill_reducing_order(const Pattern& p);
// P with its rows and columns in `order` (order[k]: the row and column that
// goes k-th), e.g. minimum_degree's.
Pattern reordered(const Pattern& p, const std::vector<int>& order);

// static int NAME(real* a, int* perm, real* dinv): a is m x m row-major,
// overwritten by L (unit, below the diagonal) and U; perm holds a label per
// row (set by the caller, e.g. the row's position in the right-hand side) and
// is permuted with the rows; dinv[i] = 1/U(i,i). Returns
// <PREFIX>STATUS_SINGULAR without dividing when a pivot column is all zero,
// and after the elimination when a reciprocal is not finite (a NaN pivot,
// or one so small that 1/U(i,i) overflows). `used_by` names the matrices it
// serves, for the comment.
// Longer than max_lines, it is split into NAME_part<j> functions of columns
// (codegen/print/function_split.h), which NAME calls in turn.
void emit_lu_factorize(const LuPlan& plan, const CPrinter& pr, const std::string& name,
                       const std::string& used_by, int max_lines, CodeWriter& out);

bool same_structure(const LuPlan& a, const LuPlan& b);

// Where a solve finds its factors: in memory (factorised at run time) or as
// constants (factorised at generation time).
struct LuFactors {
  int m = 0;
  std::function<bool(int, int)> nonzero;        // factor entry (i, j), i != j, may be nonzero
  std::function<std::string(int, int)> entry;   // C text of that entry
  std::function<std::string(int)> reciprocal;   // C text of 1 / U(i, i)
  std::function<std::string(int)> source;       // C text of the b index row i reads (its permutation)
  // Constant factors only (empty for run-time ones): the values of entry (i, j)
  // and of 1 / U(i, i), so that a solve folds a constant's sign into its
  // operator and drops unit factors instead of printing "- (-c) * y" or "* 1.0"
  // (the same results: negation and multiplication by 1 are exact).
  std::function<long double(int, int)> value;
  std::function<long double(int)> reciprocal_value;
};

// The factors of a run-time factorisation: lu[lu_offset...], perm[row_offset...]
// and dinv[row_offset...].
LuFactors runtime_factors(const LuPlan& plan, int lu_offset, int row_offset);

// A C block (in braces) that solves A x = b in place (thesis Alg. 2.5): x is
// read from b[source(i)] and the solution for row k written to b[labels[k]].
void emit_lu_solve(const LuFactors& factors, const std::vector<int>& labels, const CPrinter& pr, CodeWriter& out);

// The same solve of run-time factors as a function, static void
// NAME(const real* lu, const int* perm, const real* dinv, real* b), for a
// block solved from several places (the Newton iterations, the sensitivity
// directions). Longer than max_lines, its values go into an array y[m] and
// its substitutions into parts NAME_part<j>(lu, perm, dinv, b, y).
void emit_lu_solve_function(const LuFactors& factors, const std::vector<int>& labels, const CPrinter& pr,
                            const std::string& name, const std::string& doc, int max_lines, CodeWriter& out);

// The same solve for `rhs` right-hand sides at once, the j-th at b + j * stride
// (static void NAME(lu, perm, dinv, b)): one load of each factor entry serves
// them all, and their independent substitutions interleave. Prints nothing
// and returns false when it would be longer than max_lines.
bool emit_lu_multi_solve_function(const LuFactors& factors, const std::vector<int>& labels, int rhs, int stride,
                                  const CPrinter& pr, const std::string& name, const std::string& doc, int max_lines,
                                  CodeWriter& out);

// A C block (in braces) that solves A^T y = b in place with the factors of a
// run-time factorisation P A = L U (emit_lu_factorize) at lu[lu_offset...],
// perm[row_offset...] and dinv[row_offset...]: U^T w = b in column order,
// column j reading b[labels[j]] (the labels the rows were factorised with);
// L^T v = w backwards; then factor row i, the unknown perm[row_offset + i],
// takes v_i. (The adjoint's transposed solves.)
void emit_lu_transposed_solve(const LuPlan& plan, int lu_offset, int row_offset, const std::vector<int>& labels,
                              const CPrinter& pr, CodeWriter& out);

// LU with partial pivoting of a constant matrix at generation time. Returns
// false if a pivot column is zero.
struct ConstantLu {
  std::vector<std::vector<long double>> lu;  // L below the diagonal (unit), U on and above
  std::vector<int> perm;                     // row i of the factors is row perm[i] of the matrix
  bool factorise(std::vector<std::vector<long double>> a);
  // A^-1 b, with the factors of A.
  std::vector<long double> solve(const std::vector<long double>& b) const;
};

// A C block that makes b[labels] := A^-T b[labels] for a constant A, from A^-1
// computed here with its factors.
void emit_constant_transposed_solve(const ConstantLu& lu, const std::vector<int>& labels, const CPrinter& pr,
                                    CodeWriter& out);

// The factors of a constant factorisation, as literals; row i reads b[labels[perm[i]]].
LuFactors constant_factors(const ConstantLu& lu, const std::vector<int>& labels, const CPrinter& pr);

}  // namespace irkgen::codegen
