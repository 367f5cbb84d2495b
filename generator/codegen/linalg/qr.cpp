#include "codegen/linalg/qr.h"

#include <functional>

#include <stdexcept>

#include "codegen/linalg/reciprocal_check.h"
#include "graph/graph.h"

namespace irkgen::codegen {

QrPlan plan_qr(const Pattern& matrix) {
  QrPlan plan;
  plan.m = static_cast<int>(matrix.size());
  plan.fill = matrix;
  const int m = plan.m;
  for (int k = 0; k < m; ++k) {
    std::vector<int> rows;  // rows >= k that may be nonzero in column k
    for (int i = k; i < m; ++i)
      if (plan.fill[i][k]) rows.push_back(i);
    if (rows.empty())
      throw std::runtime_error("the Newton matrix is structurally singular (column " + std::to_string(k) + ")");
    std::vector<int> below;
    for (int i : rows)
      if (i != k) below.push_back(i);
    if (!below.empty()) {
      if (rows.front() != k) rows.insert(rows.begin(), k);
      for (int j = k; j < m; ++j) {
        bool touched = false;
        for (int i : rows) touched = touched || plan.fill[i][j];
        if (!touched) continue;
        for (int i : rows) plan.fill[i][j] = true;
        if (j > k) plan.flops += 2 * static_cast<long>(rows.size());
      }
      plan.flops += static_cast<long>(rows.size());  // the column's norm
    }
    plan.reflected.push_back(below);
  }
  return plan;
}

bool same_structure(const QrPlan& a, const QrPlan& b) { return a.fill == b.fill && a.reflected == b.reflected; }

namespace {

std::string at(int m, int i, int j) { return "a[" + std::to_string(i * m + j) + "]"; }

}  // namespace

void emit_qr_factorize(const QrPlan& plan, const CPrinter& pr, const std::string& name, const std::string& used_by,
                       CodeWriter& out) {
  const int m = plan.m;
  const std::string r = pr.real();
  bool reflects = false;
  CodeWriter body;
  for (int k = 0; k < m; ++k) {
    const std::vector<int>& below = plan.reflected[k];
    const std::string kk = at(m, k, k), dinv = "dinv[" + std::to_string(k) + "]";
    if (below.empty()) {
      body.comment("column " + std::to_string(k) + ": nothing below the diagonal, R(k,k) = a(k,k), tau = 0");
      body.line("if (!(" + pr.macro("PIVOT_ABS") + "(" + kk + ") > 0)) return " + pr.macro("STATUS_SINGULAR") + ";");
      body.line(dinv + " = " + pr.literal(1) + " / " + kk + ";");
      body.line(kk + " = " + pr.literal(0) + ";");
      continue;
    }
    reflects = true;
    body.comment("column " + std::to_string(k) + ": reflector of rows " + std::to_string(k) + ".." +
                 std::to_string(below.back()));
    std::string norm = kk + " * " + kk;
    for (int i : below) norm += " + " + at(m, i, k) + " * " + at(m, i, k);
    body.line("alpha = " + pr.math_macro(graph::Op::Sqrt) + "(" + norm + ");");
    body.line("if (!(alpha > 0)) return " + pr.macro("STATUS_SINGULAR") + ";");
    body.line("if (" + kk + " < 0) alpha = -alpha;");
    body.line("v0 = " + kk + " + alpha;");
    body.line("scale = " + pr.literal(1) + " / v0;");
    for (int i : below) body.line(at(m, i, k) + " *= scale;");
    body.line("tau = v0 / alpha;");
    body.line(kk + " = tau;");
    body.line(dinv + " = " + pr.literal(-1) + " / alpha;");
    for (int j = k + 1; j < m; ++j) {
      if (!plan.fill[k][j]) continue;  // a column the reflector does not reach
      std::string dot = at(m, k, j);
      for (int i : below) dot += " + " + at(m, i, k) + " * " + at(m, i, j);
      body.line("s = tau * (" + dot + ");");
      body.line(at(m, k, j) + " -= s;");
      for (int i : below) body.line(at(m, i, j) + " -= s * " + at(m, i, k) + ";");
    }
  }
  emit_reciprocal_check(pr, m, body);
  body.line("return " + pr.macro("STATUS_OK") + ";");

  out.comment("Householder QR (thesis 2.4.2, C.2) of " + used_by + ", " + std::to_string(m) + "x" +
              std::to_string(m) + ", unrolled over its structural pattern: about " + std::to_string(plan.flops) +
              " multiply-adds.");
  out.line("static int " + name + "(" + r + "* a, " + r + "* dinv)");
  out.open("");
  if (reflects) out.line(r + " alpha, v0, scale, tau, s;");
  out.block(body.str());
  out.close();
  out.line("");
}

namespace {

// b := H_k b with the reflector H_k = I - tau v v^T of column k (v_k = 1,
// tau on the diagonal, v below it), which is its own transpose.
void reflect(const QrPlan& plan, int k, const std::function<std::string(int)>& b,
             const std::function<std::string(int, int)>& lu, CodeWriter& out) {
  const std::vector<int>& below = plan.reflected[static_cast<std::size_t>(k)];
  if (below.empty()) return;
  std::string dot = b(k);
  for (int i : below) dot += " + " + lu(i, k) + " * " + b(i);
  out.line("s = " + lu(k, k) + " * (" + dot + ");");
  out.line(b(k) + " -= s;");
  for (int i : below) out.line(b(i) + " -= s * " + lu(i, k) + ";");
}

bool reflects(const QrPlan& plan) {
  for (const auto& below : plan.reflected)
    if (!below.empty()) return true;
  return false;
}

// A x = b (Q^T b, then R x by back substitution) or, `transposed`, A^T x = b
// (R^T y = b by forward substitution, then x = Q y).
void emit_qr_block(const QrPlan& plan, int lu_offset, int row_offset, const std::vector<int>& labels,
                   const CPrinter& pr, bool transposed, CodeWriter& out) {
  const int m = plan.m;
  auto b = [&](int i) { return "b[" + std::to_string(labels[static_cast<std::size_t>(i)]) + "]"; };
  auto lu = [&](int i, int j) { return "lu[" + std::to_string(lu_offset + i * m + j) + "]"; };
  // b_k = (b_k - sum over the entries (k, j) of R, or (j, k) of R^T, times b_j) / R(k, k).
  auto substitute = [&](int k, const std::vector<int>& others) {
    std::string v = b(k);
    for (int j : others) v += " - " + (transposed ? lu(j, k) : lu(k, j)) + " * " + b(j);
    const std::string d = "dinv[" + std::to_string(row_offset + k) + "]";
    out.line(b(k) + " = " + (others.empty() ? v : "(" + v + ")") + " * " + d + ";");
  };
  out.open("");
  if (reflects(plan)) out.line(pr.real() + " s;");
  if (!transposed) {
    // Q^T b, reflector by reflector; then R x = Q^T b, each row from its last
    // column to the diagonal so that x_k+1, finished last, is subtracted last
    // (as in lu.cpp).
    for (int k = 0; k < m; ++k) reflect(plan, k, b, lu, out);
    for (int k = m - 1; k >= 0; --k) {
      std::vector<int> others;
      for (int j = m - 1; j > k; --j)
        if (plan.fill[k][j]) others.push_back(j);
      substitute(k, others);
    }
  } else {
    for (int k = 0; k < m; ++k) {  // row k of R^T is column k of R
      std::vector<int> others;
      for (int j = 0; j < k; ++j)
        if (plan.fill[j][k]) others.push_back(j);
      substitute(k, others);
    }
    for (int k = m; k-- > 0;) reflect(plan, k, b, lu, out);  // x = H_0 ... H_{m-1} y
  }
  out.close();
}

}  // namespace

void emit_qr_solve(const QrPlan& plan, int lu_offset, int row_offset, const std::vector<int>& labels,
                   const CPrinter& pr, CodeWriter& out) {
  emit_qr_block(plan, lu_offset, row_offset, labels, pr, false, out);
}

void emit_qr_transposed_solve(const QrPlan& plan, int lu_offset, int row_offset, const std::vector<int>& labels,
                              const CPrinter& pr, CodeWriter& out) {
  emit_qr_block(plan, lu_offset, row_offset, labels, pr, true, out);
}

}  // namespace irkgen::codegen
