#include "codegen/linalg/lu.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "codegen/linalg/reciprocal_check.h"
#include "codegen/print/function_split.h"

namespace irkgen::codegen {

LuPlan plan_lu(const Pattern& matrix) {
  LuPlan plan;
  plan.m = static_cast<int>(matrix.size());
  plan.fill = matrix;
  const int m = plan.m;
  for (int k = 0; k < m; ++k) {
    std::vector<int> cand;
    for (int i = k; i < m; ++i)
      if (plan.fill[i][k]) cand.push_back(i);
    if (cand.empty())
      throw std::runtime_error("the Newton matrix is structurally singular (column " + std::to_string(k) + ")");
    std::vector<int> rows = cand;
    if (cand.front() != k) rows.insert(rows.begin(), k);
    std::vector<bool> uni(static_cast<std::size_t>(m), false);
    for (int i : rows)
      for (int j = 0; j < m; ++j) uni[j] = uni[j] || plan.fill[i][j];
    for (int i : rows) plan.fill[i] = uni;
    plan.candidates.push_back(cand);
  }
  for (int k = 0; k < m; ++k) {
    for (int i : plan.candidates[k]) plan.flops += static_cast<long>(crout_terms(plan, i, k).size());
    for (int j = k + 1; j < m; ++j)
      if (plan.fill[k][j]) plan.flops += static_cast<long>(crout_terms(plan, k, j).size());
  }
  return plan;
}

std::vector<int> crout_terms(const LuPlan& plan, int i, int j) {
  std::vector<int> terms;
  for (int t = 0; t < std::min(i, j); ++t)
    if (plan.fill[i][t] && plan.fill[t][j]) terms.push_back(t);
  return terms;
}

namespace {

std::string at(const LuPlan& plan, int i, int j) { return "a[" + std::to_string(i * plan.m + j) + "]"; }

// In double precision a factorisation of this many unknowns or more stays
// out of its caller, as the LU solves do: inlined into P_newton_matrix, the
// two compete for 16 double registers (x86-64 SSE2, Cortex-M7 FPv5-D16); the
// kite DAE's 12-unknown one took 2.3 M more x86 instructions in 300 calls
// than on its own. With the Cortex-M4F's 32 float registers inlining is the
// cheaper (kite DAE and quadrotor gl4: 0.6% and 1.0% fewer instructions).
constexpr int kSeparateFactorisation = 8;

}  // namespace

bool same_structure(const LuPlan& a, const LuPlan& b) { return a.fill == b.fill && a.candidates == b.candidates; }

void emit_lu_factorize(const LuPlan& plan, const CPrinter& pr, const std::string& name,
                       const std::string& used_by, int max_lines, CodeWriter& out) {
  const int m = plan.m;
  const std::string r = pr.real();
  const std::string abs = pr.macro("PIVOT_ABS");
  // Crout order: column k of L and row k of U each entry as one sum over the
  // columns before k, so every entry is stored once where eliminating column
  // by column stored it after each update (the same subtractions in the same
  // order: the same roundings). Chunks of code, each self-contained, and the
  // scratch variables each needs, between which a long factorisation is
  // split: a column, or when a column alone is longer than max_lines each of
  // its sums and its pivot choice, exchange and scaling (fewer parts cost
  // fewer calls).
  std::vector<std::string> chunks;
  std::vector<bool> searches;
  auto add_chunk = [&](const std::string& code, bool search) {
    chunks.push_back(code);
    searches.push_back(search);
  };
  // a(i, j) - sum_t L(i, t) U(t, j) over the earlier columns t, or "" when
  // no earlier column reaches (i, j).
  auto reduced = [&](int i, int j) {
    const std::vector<int> terms = crout_terms(plan, i, j);
    if (terms.empty()) return std::string();
    std::string sum = at(plan, i, j) + " = " + at(plan, i, j);
    for (int t : terms) sum += " - " + at(plan, i, t) + " * " + at(plan, t, j);
    return sum + ";";
  };
  for (int k = 0; k < m; ++k) {
    const std::vector<int>& cand = plan.candidates[k];
    const std::string kk = at(plan, k, k);
    const bool search = !(cand.size() == 1 && cand[0] == k);
    std::vector<std::string> column_sums, row_sums;
    for (int i : cand) column_sums.push_back(reduced(i, k));
    for (int j = k + 1; j < m; ++j)
      if (plan.fill[k][j]) row_sums.push_back(reduced(k, j));
    // What the column's code does, in order: e.g. "column 2: its sums over the
    // earlier columns, pivot among rows, row 2 of U"
    auto has_sum = [](const std::vector<std::string>& sums) {
      return std::any_of(sums.begin(), sums.end(), [](const std::string& sum) { return !sum.empty(); });
    };
    std::string what = "column " + std::to_string(k) + ": ";
    if (has_sum(column_sums)) what += "its sums over the earlier columns, ";
    what += cand.size() > 1 ? "pivot among rows" : "pivot row";
    if (has_sum(row_sums)) what += ", row " + std::to_string(k) + " of U";
    CodeWriter head, body;
    head.comment(what);
    if (!search) {
      body.line("if (!(" + abs + "(" + kk + ") > 0)) return " + pr.macro("STATUS_SINGULAR") + ";");
    } else {
      body.line("p = " + std::to_string(cand[0]) + ";");
      body.line("pivot_abs = " + abs + "(" + at(plan, cand[0], k) + ");");
      for (std::size_t c = 1; c < cand.size(); ++c) {
        const std::string v = abs + "(" + at(plan, cand[c], k) + ")";
        body.open("if (" + v + " > pivot_abs)");
        body.line("p = " + std::to_string(cand[c]) + ";");
        body.line("pivot_abs = " + v + ";");
        body.close();
      }
      body.line("if (!(pivot_abs > 0)) return " + pr.macro("STATUS_SINGULAR") + ";");
      body.open("if (p != " + std::to_string(k) + ")");
      body.line("row = a + p * " + std::to_string(m) + ";");
      for (int j = 0; j < m; ++j) {
        if (!plan.fill[k][j]) continue;
        const std::string kj = at(plan, k, j);
        body.line("tmp = " + kj + "; " + kj + " = row[" + std::to_string(j) + "]; row[" + std::to_string(j) +
                  "] = tmp;");
      }
      body.line("itmp = perm[" + std::to_string(k) + "]; perm[" + std::to_string(k) + "] = perm[p]; perm[p] = itmp;");
      body.close();
    }
    const std::string reciprocal = "dinv[" + std::to_string(k) + "]";
    body.line(reciprocal + " = " + pr.literal(1) + " / " + kk + ";");
    // after the exchange, every candidate row but k may be nonzero in column k
    for (int i : cand)
      if (i != k) body.line(at(plan, i, k) + " *= " + reciprocal + ";");
    // its sums over the earlier columns, its pivot and scaling, the sums of
    // its row of U
    std::vector<std::pair<std::string, bool>> pieces;
    for (const std::string& sum : column_sums)
      if (!sum.empty()) pieces.emplace_back(sum + "\n", false);
    pieces.emplace_back(body.str(), search);
    for (const std::string& sum : row_sums)
      if (!sum.empty()) pieces.emplace_back(sum + "\n", false);
    pieces.front().first = head.str() + pieces.front().first;
    std::string column;
    for (const auto& piece : pieces) column += piece.first;
    if (line_count(column) <= max_lines) {
      add_chunk(column, search);
      continue;
    }
    for (const auto& [code, searches_pivot] : pieces) add_chunk(code, searches_pivot);
  }
  const std::string signature = "(" + r + "* a, int* perm, " + r + "* dinv)";
  // static int fn(a, perm, dinv) { scratch; chunks [first, last) ...: the caller closes it.
  // A part whose columns take no reciprocal leaves dinv to a later one (or
  // to the reciprocal check after the parts).
  auto open_chunks = [&](const std::string& qualifiers, const std::string& fn, std::size_t first, std::size_t last,
                         bool part) {
    const bool search = std::find(searches.begin() + first, searches.begin() + last, true) != searches.begin() + last;
    out.line(qualifiers + " int " + fn + signature);
    out.open("");
    if (search) {
      out.line(r + " pivot_abs, tmp;");
      out.line(r + "* row;");
      out.line("int p, itmp;");
    }
    if (!search) out.line("(void)perm;  /* no row exchange is possible in this structure */");
    bool reads_dinv = false;
    for (std::size_t c = first; c < last; ++c) reads_dinv = reads_dinv || chunks[c].find("dinv[") != std::string::npos;
    if (part && !reads_dinv) out.line("(void)dinv;");
    for (std::size_t c = first; c < last; ++c) out.block(chunks[c]);
  };
  const std::string doc = "LU factorisation with partial pivoting (thesis Alg. 2.2) of " + used_by + ", " +
                          std::to_string(m) + "x" + std::to_string(m) + ", in Crout order (each column of L, "
                          "then each row of U, as a sum over the earlier ones), unrolled over its structural "
                          "pattern: " +
                          std::to_string(plan.flops) + " multiply-add" + (plan.flops == 1 ? "" : "s") + ".";
  const auto runs = split_runs(chunks, max_lines);
  if (runs.size() == 1) {
    out.comment(doc);
    const bool separate = m >= kSeparateFactorisation && pr.precision() == Precision::Double;
    open_chunks(separate ? "static " + pr.separate() : std::string("static"), name, 0, chunks.size(), false);
  } else {
    for (std::size_t j = 0; j < runs.size(); ++j) {
      out.comment("Part " + std::to_string(j + 1) + " of " + name + ", in order of its columns (" +
                  split_note(max_lines) + ").");
      open_chunks("static " + pr.separate(), part_name(name, j), runs[j].first, runs[j].second, true);
      out.line("return " + pr.macro("STATUS_OK") + ";");
      out.close();
      out.line("");
    }
    out.comment(doc + " In " + std::to_string(runs.size()) + " parts.");
    out.line("static int " + name + signature);
    out.open("");
    out.line("int status;");
    for (std::size_t j = 0; j < runs.size(); ++j) {
      out.line("status = " + part_name(name, j) + "(a, perm, dinv);");
      out.line("if (status != " + pr.macro("STATUS_OK") + ") return status;");
    }
  }
  emit_reciprocal_check(pr, m, out);
  out.line("return " + pr.macro("STATUS_OK") + ";");
  out.close();
  out.line("");
}

LuFactors runtime_factors(const LuPlan& plan, int lu_offset, int row_offset) {
  LuFactors f;
  f.m = plan.m;
  const int m = plan.m;
  f.nonzero = [&plan](int i, int j) { return static_cast<bool>(plan.fill[i][j]); };
  f.entry = [m, lu_offset](int i, int j) { return "lu[" + std::to_string(lu_offset + i * m + j) + "]"; };
  f.reciprocal = [row_offset](int i) { return "dinv[" + std::to_string(row_offset + i) + "]"; };
  f.source = [row_offset](int i) { return "perm[" + std::to_string(row_offset + i) + "]"; };
  return f;
}

bool ConstantLu::factorise(std::vector<std::vector<long double>> a) {
  const int m = static_cast<int>(a.size());
  perm.resize(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) perm[i] = i;
  for (int k = 0; k < m; ++k) {
    int p = k;
    for (int i = k + 1; i < m; ++i)
      if (std::fabs(a[i][k]) > std::fabs(a[p][k])) p = i;
    if (a[p][k] == 0) return false;
    std::swap(a[k], a[p]);
    std::swap(perm[k], perm[p]);
    for (int i = k + 1; i < m; ++i) {
      const long double l = a[i][k] / a[k][k];
      a[i][k] = l;
      for (int j = k + 1; j < m; ++j) a[i][j] -= l * a[k][j];
    }
  }
  lu = a;
  return true;
}

std::vector<long double> ConstantLu::solve(const std::vector<long double>& b) const {
  const std::size_t m = lu.size();
  std::vector<long double> y(m);
  for (std::size_t i = 0; i < m; ++i) y[i] = b[static_cast<std::size_t>(perm[i])];
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t j = 0; j < i; ++j) y[i] -= lu[i][j] * y[j];
  for (std::size_t i = m; i-- > 0;) {
    for (std::size_t j = i + 1; j < m; ++j) y[i] -= lu[i][j] * y[j];
    y[i] /= lu[i][i];
  }
  return y;
}

LuFactors constant_factors(const ConstantLu& c, const std::vector<int>& labels, const CPrinter& pr) {
  LuFactors f;
  f.m = static_cast<int>(c.lu.size());
  f.nonzero = [&c](int i, int j) { return c.lu[i][j] != 0; };
  f.entry = [&c, &pr](int i, int j) { return pr.operand(c.lu[i][j]); };
  f.reciprocal = [&c, &pr](int i) { return pr.operand(1 / c.lu[i][i]); };
  f.source = [&c, &labels](int i) { return std::to_string(labels[static_cast<std::size_t>(c.perm[i])]); };
  f.value = [&c](int i, int j) { return c.lu[i][j]; };
  f.reciprocal_value = [&c](int i) { return 1 / c.lu[i][i]; };
  return f;
}

namespace {

// One step of a solve and the arguments it reads.
struct SolveStep {
  std::string code;
  bool reads_b = false, reads_perm = false, reads_lu = false, reads_dinv = false;
};

// The steps of the solve (thesis Alg. 2.5), in order: y = P b, the forward
// substitution of each row of L, the back substitution of each row of U,
// b = y. The values are scalars y<i> declared by the first step, or, for a
// solve in parts, entries y[i] of an array the parts share. With `rhs`
// right-hand sides, the j-th at b + j * stride, each statement is printed for
// each of them in turn (y<i>_<j>): one load of a factor serves them all, and
// their substitutions are independent.
std::vector<SolveStep> solve_steps(const LuFactors& f, const std::vector<int>& labels, const CPrinter& pr,
                                   bool in_array, int rhs = 1, int stride = 0) {
  const int m = f.m;
  auto y = [in_array, rhs](int i, int j) {
    return in_array ? element("y", i) : "y" + std::to_string(i) + (rhs > 1 ? "_" + std::to_string(j) : "");
  };
  auto b_at = [stride](const std::string& index, int j) {
    return "b[" + index + (j > 0 ? " + " + std::to_string(j * stride) : "") + "]";
  };
  std::vector<SolveStep> steps;
  CodeWriter load;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < rhs; ++j) load.line((in_array ? "" : pr.real() + " ") + y(i, j) + " = " + b_at(f.source(i), j) + ";");
  steps.push_back({load.str(), true, true, false, false});
  // " - F(i, k) * y_k" as a term of a sum; for constant factors " + c * y_k"
  // when F(i, k) = -c < 0, and without the factor when it is 1 or -1.
  auto minus_term = [&](int i, int k, int j) {
    if (!f.value) return " - " + f.entry(i, k) + " * " + y(k, j);
    const long double v = f.value(i, k), magnitude = v < 0 ? -v : v;
    return std::string(v < 0 ? " + " : " - ") + (magnitude == 1 ? y(k, j) : pr.literal(magnitude) + " * " + y(k, j));
  };
  // Row by row, each y_i a sum over its row of L: the same roundings as
  // column by column, but only the finished y_k stay live (x86-64 spilled the
  // updated y_i of two right-hand sides: the chain's paired solves took 5%
  // longer).
  for (int i = 1; i < m; ++i) {
    CodeWriter row;
    for (int j = 0; j < rhs; ++j) {
      std::string sum = y(i, j);
      for (int k = 0; k < i; ++k)
        if (f.nonzero(i, k)) sum += minus_term(i, k, j);
      if (sum != y(i, j)) row.line(y(i, j) + " = " + sum + ";");
    }
    if (!row.str().empty()) steps.push_back({row.str(), false, false, true, false});
  }
  // Each row of U from its last column to the diagonal: y_i+1, finished
  // last, enters y_i's sum last, so the subtractions of the other terms do
  // not wait for it (the chain's paired solves took 16% longer on x86-64
  // with y_i+1 first, each y_i waiting for the whole sum of the one below).
  for (int i = m - 1; i >= 0; --i) {
    std::string code;
    bool any = false;
    for (int j = 0; j < rhs; ++j) {
      std::string sum = y(i, j);
      any = false;
      for (int k = m - 1; k > i; --k)
        if (f.nonzero(i, k)) {
          sum += minus_term(i, k, j);
          any = true;
        }
      const std::string value = any ? "(" + sum + ")" : sum;
      const long double reciprocal = f.reciprocal_value ? f.reciprocal_value(i) : 0;
      if (reciprocal == 1)
        code += any ? y(i, j) + " = " + sum + ";\n" : "";
      else if (reciprocal == -1)
        code += y(i, j) + " = -" + value + ";\n";
      else
        code += y(i, j) + " = " + value + " * " + f.reciprocal(i) + ";\n";
    }
    if (!code.empty()) steps.push_back({code, false, false, any, true});
  }
  CodeWriter store;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < rhs; ++j) store.line(element("b", labels[i] + j * stride) + " = " + y(i, j) + ";");
  steps.push_back({store.str(), true, false, false, false});
  return steps;
}

// "(void)lu; " for each argument of a solve function that `steps` do not read.
std::string unused_arguments(const std::vector<SolveStep>& steps, std::size_t first, std::size_t last) {
  bool b = false, perm = false, lu = false, dinv = false;
  for (std::size_t i = first; i < last; ++i) {
    b = b || steps[i].reads_b;
    perm = perm || steps[i].reads_perm;
    lu = lu || steps[i].reads_lu;
    dinv = dinv || steps[i].reads_dinv;
  }
  std::string text;
  if (!lu) text += "(void)lu; ";
  if (!perm) text += "(void)perm; ";
  if (!dinv) text += "(void)dinv; ";
  if (!b) text += "(void)b; ";
  if (!text.empty()) text.pop_back();
  return text;
}

// "(const real* lu, const int* perm, const real* dinv, real* b": the
// arguments of a solve function, open for a part's y.
std::string solve_arguments(const CPrinter& pr) {
  const std::string r = pr.real();
  return "(const " + r + "* lu, const int* perm, const " + r + "* dinv, " + r + "* b";
}

// The function `head` of the solve steps [first, last); the unused
// arguments are named after the first step, which may hold the declarations
// of y<i>.
void emit_steps_function(const std::string& head, const std::vector<SolveStep>& steps, std::size_t first,
                         std::size_t last, CodeWriter& out) {
  out.line(head);
  out.open("");
  const std::string unused = unused_arguments(steps, first, last);
  for (std::size_t i = first; i < last; ++i) {
    out.block(steps[i].code);
    if (i == first && !unused.empty()) out.line(unused);
  }
  out.close();
  out.line("");
}

}  // namespace

void emit_lu_solve(const LuFactors& f, const std::vector<int>& labels, const CPrinter& pr, CodeWriter& out) {
  out.open("");
  for (const SolveStep& step : solve_steps(f, labels, pr, false)) out.block(step.code);
  out.close();
}

void emit_lu_solve_function(const LuFactors& f, const std::vector<int>& labels, const CPrinter& pr,
                            const std::string& name, const std::string& doc, int max_lines, CodeWriter& out) {
  const std::string r = pr.real();
  const std::string head = "static " + pr.separate() + " void ";
  std::vector<int> lines;
  for (const SolveStep& step : solve_steps(f, labels, pr, false)) lines.push_back(line_count(step.code));
  const auto runs = split_runs(lines, max_lines);
  const std::vector<SolveStep> steps = solve_steps(f, labels, pr, runs.size() > 1);
  if (runs.size() == 1) {
    out.comment(doc);
    emit_steps_function(head + name + solve_arguments(pr) + ")", steps, 0, steps.size(), out);
    return;
  }
  for (std::size_t j = 0; j < runs.size(); ++j) {
    out.comment("Part " + std::to_string(j + 1) + " of " + name + ", in the order of its substitutions, on y[] (" +
                split_note(max_lines) + ").");
    emit_steps_function(head + part_name(name, j) + solve_arguments(pr) + ", " + r + "* y)", steps, runs[j].first,
                        runs[j].second, out);
  }
  out.comment(doc + " In " + std::to_string(runs.size()) + " parts.");
  out.line(head + name + solve_arguments(pr) + ")");
  out.open("");
  out.line(r + " y[" + std::to_string(f.m) + "];");
  for (std::size_t j = 0; j < runs.size(); ++j) out.line(part_name(name, j) + "(lu, perm, dinv, b, y);");
  out.close();
  out.line("");
}

void emit_lu_transposed_solve(const LuPlan& plan, int lu_offset, int row_offset, const std::vector<int>& labels,
                              const CPrinter& pr, CodeWriter& out) {
  const int m = plan.m;
  const auto lu = [&](int i, int j) { return element("lu", lu_offset + i * m + j); };
  out.open("");
  out.line(pr.real() + " y[" + std::to_string(m) + "];");
  for (int j = 0; j < m; ++j) {
    std::string sum = element("b", labels[static_cast<std::size_t>(j)]);
    bool terms = false;
    for (int i = 0; i < j; ++i)
      if (plan.fill[i][j]) {
        sum += " - " + lu(i, j) + " * " + element("y", i);
        terms = true;
      }
    out.line(element("y", j) + " = " + (terms ? "(" + sum + ")" : sum) + " * " + element("dinv", row_offset + j) + ";");
  }
  for (int i = m - 1; i-- > 0;) {
    std::string sum;
    for (int j = i + 1; j < m; ++j)
      if (plan.fill[j][i]) sum += " - " + lu(j, i) + " * " + element("y", j);
    if (!sum.empty()) out.line(element("y", i) + " = " + element("y", i) + sum + ";");
  }
  for (int i = 0; i < m; ++i) out.line("b[" + element("perm", row_offset + i) + "] = " + element("y", i) + ";");
  out.close();
}

void emit_constant_transposed_solve(const ConstantLu& lu, const std::vector<int>& labels, const CPrinter& pr,
                                    CodeWriter& out) {
  const std::size_t n = labels.size();
  std::vector<std::vector<long double>> inverse(n, std::vector<long double>(n));  // inverse[row][col] of A^-1
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<long double> unit(n, 0);
    unit[k] = 1;
    const std::vector<long double> column = lu.solve(unit);
    for (std::size_t row = 0; row < n; ++row) inverse[row][k] = column[row];
  }
  out.open("");
  out.line(pr.real() + " y[" + std::to_string(n) + "];");
  for (std::size_t l = 0; l < n; ++l) {  // y_l = sum_k (A^-1)_kl b_k
    std::string sum;
    for (std::size_t k = 0; k < n; ++k) {
      const long double c = inverse[k][l];
      if (c == 0) continue;
      const std::string term = (c == 1 || c == -1 ? "" : pr.operand(std::fabs(c)) + " * ") + element("b", labels[k]);
      sum += sum.empty() ? (c < 0 ? "-" : "") + term : (c < 0 ? " - " : " + ") + term;
    }
    out.line(element("y", static_cast<int>(l)) + " = " + (sum.empty() ? pr.literal(0) : sum) + ";");
  }
  for (std::size_t l = 0; l < n; ++l) out.line(element("b", labels[l]) + " = " + element("y", static_cast<int>(l)) + ";");
  out.close();
}

bool emit_lu_multi_solve_function(const LuFactors& f, const std::vector<int>& labels, int rhs, int stride,
                                  const CPrinter& pr, const std::string& name, const std::string& doc, int max_lines,
                                  CodeWriter& out) {
  const std::vector<SolveStep> steps = solve_steps(f, labels, pr, false, rhs, stride);
  int lines = 0;
  for (const SolveStep& step : steps) lines += line_count(step.code);
  if (lines > max_lines) return false;
  out.comment(doc);
  emit_steps_function("static " + pr.separate() + " void " + name + solve_arguments(pr) + ")", steps, 0, steps.size(),
                      out);
  return true;
}

std::vector<int> minimum_degree(const Pattern& p) {
  const std::size_t n = p.size();
  std::vector<std::vector<bool>> adjacent(n, std::vector<bool>(n, false));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (i != j && (p[i][j] || p[j][i])) adjacent[i][j] = true;
  std::vector<bool> done(n, false);
  std::vector<int> order;
  for (std::size_t step = 0; step < n; ++step) {
    std::size_t best = n, best_degree = n + 1;
    for (std::size_t v = 0; v < n; ++v) {
      if (done[v]) continue;
      const std::size_t degree = static_cast<std::size_t>(std::count(adjacent[v].begin(), adjacent[v].end(), true));
      if (degree < best_degree) best = v, best_degree = degree;
    }
    done[best] = true;
    order.push_back(static_cast<int>(best));
    for (std::size_t a = 0; a < n; ++a) {
      if (!adjacent[best][a]) continue;
      adjacent[a][best] = false;
      for (std::size_t b = 0; b < n; ++b)
        if (b != a && adjacent[best][b]) adjacent[a][b] = true;
    }
    std::fill(adjacent[best].begin(), adjacent[best].end(), false);
  }
  return order;
}

std::vector<int> markowitz_order(const Pattern& p) {
  const std::size_t n = p.size();
  Pattern filled = p;
  std::vector<bool> done(n, false);
  std::vector<int> order;
  for (std::size_t step = 0; step < n; ++step) {
    std::size_t best = n, best_cost = 0;
    for (std::size_t v = 0; v < n; ++v) {
      if (done[v]) continue;
      std::size_t row = 0, column = 0;
      for (std::size_t u = 0; u < n; ++u) {
        if (done[u] || u == v) continue;
        row += filled[v][u] ? 1 : 0;
        column += filled[u][v] ? 1 : 0;
      }
      if (best == n || row * column < best_cost) best = v, best_cost = row * column;
    }
    done[best] = true;
    order.push_back(static_cast<int>(best));
    for (std::size_t a = 0; a < n; ++a) {
      if (done[a] || !filled[a][best]) continue;
      for (std::size_t b = 0; b < n; ++b)
        if (!done[b] && filled[best][b]) filled[a][b] = true;
    }
  }
  return order;
}

std::vector<int> fill_reducing_order(const Pattern& p) {
  const std::vector<int> degree = minimum_degree(p), markowitz = markowitz_order(p);
  return plan_lu(reordered(p, markowitz)).flops < plan_lu(reordered(p, degree)).flops ? markowitz : degree;
}

Pattern reordered(const Pattern& p, const std::vector<int>& order) {
  Pattern out(p.size(), std::vector<bool>(p.size(), false));
  for (std::size_t r = 0; r < p.size(); ++r)
    for (std::size_t c = 0; c < p.size(); ++c) out[r][c] = p[static_cast<std::size_t>(order[r])][static_cast<std::size_t>(order[c])];
  return out;
}

}  // namespace irkgen::codegen
