#include "codegen/adjoint/transposed_solve.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace irkgen::codegen {
namespace {

class TransposedSolve {
 public:
  TransposedSolve(const EmitContext& ctx, const NewtonStructure& newton)
      : ctx_(ctx), newton_(newton), eq_{ctx.model, ctx.fns, ctx.tableau, ctx.h} {}

  TransposedSolveUses emit(CodeWriter& out) {
    std::vector<std::size_t> owner(static_cast<std::size_t>(ctx_.nk()));
    for (std::size_t b = 0; b < newton_.blocks.size(); ++b)
      for (int i : newton_.blocks[b].stages)
        for (int q : newton_.blocks[b].members) owner[static_cast<std::size_t>(i * ctx_.ny() + q)] = b;
    for (std::size_t b = newton_.blocks.size(); b-- > 0;) {
      const NewtonBlock& block = newton_.blocks[b];
      if (block.householder || block.shares_factors_of >= 0)
        throw std::logic_error("the adjoint's transposed solve takes LU blocks with factors of their own");
      for (int i : block.stages)
        for (int q : block.members) {  // b_r -= sum over the later blocks' rows s of M(s, r) y_s
          const int r = i * ctx_.ny() + q;
          LinearCombination v(ctx_);
          v.add(element("b", r));
          bool any = false;
          for (int s = 0; s < ctx_.nk(); ++s)
            if (owner[static_cast<std::size_t>(s)] > b) any = subtract_entry(s, r, v) || any;
          if (any) out.line(element("b", r) + " = " + v.str() + ";");
        }
      diagonal(block, out);
    }
    return uses_;
  }

 private:
  // v -= M(s, r) b_s; whether M(s, r) has a term.
  bool subtract_entry(int s, int r, LinearCombination& v) {
    const int ny = ctx_.ny();
    bool any = false;
    newton_terms(eq_, s / ny, r / ny, s % ny, r % ny, [&](long double coefficient, const ModelFunctions::Entry* e) {
      any = true;
      if (!e) {
        v.add(-coefficient, element("b", s));
        return;
      }
      uses_.jac = uses_.jac || !e->constant;
      v.add_jacobian(-coefficient, (s / ny) * ctx_.varying(), e->row, e->col, element("b", s));
    });
    return any;
  }

  void diagonal(const NewtonBlock& block, CodeWriter& out) {
    if (block.identity) return;
    if (block.constant) {
      constant_transposed(block.constant_lu, block.unknowns, out);
      return;
    }
    const Elimination& el = block.eliminated;
    for (std::size_t c = 0; c < block.unknowns.size() && !el.empty(); ++c) {  // b_R -= C^T b_E
      LinearCombination v(ctx_);
      v.add(element("b", block.unknowns[c]));
      for (std::size_t k = 0; k < el.unknowns.size(); ++k) v.add(-el.recovery[k][c], element("b", el.unknowns[k]));
      out.line(element("b", block.unknowns[c]) + " = " + v.str() + ";");
    }
    runtime_transposed(block, out);
    if (el.empty()) return;
    for (int e : el.unknowns) {  // b_E -= M_RE^T y_R
      LinearCombination v(ctx_);
      v.add(element("b", e));
      bool any = false;
      for (int rr : block.unknowns) any = subtract_entry(rr, e, v) || any;
      if (any) out.line(element("b", e) + " = " + v.str() + ";");
    }
    if (!el.identity) constant_transposed(el.lu, el.unknowns, out);
  }

  // b_labels := D^-T b_labels, D^-1 from its generation-time factors.
  void constant_transposed(const ConstantLu& lu, const std::vector<int>& labels, CodeWriter& out) const {
    const std::size_t n = labels.size();
    std::vector<std::vector<long double>> inverse(n, std::vector<long double>(n));  // inverse[row][col] of D^-1
    for (std::size_t k = 0; k < n; ++k) {
      std::vector<long double> unit(n, 0);
      unit[k] = 1;
      const std::vector<long double> column = lu.solve(unit);
      for (std::size_t row = 0; row < n; ++row) inverse[row][k] = column[row];
    }
    out.open("");
    out.line(ctx_.pr.real() + " y[" + std::to_string(n) + "];");
    for (std::size_t l = 0; l < n; ++l) {
      LinearCombination v(ctx_);
      for (std::size_t k = 0; k < n; ++k) v.add(inverse[k][l], element("b", labels[k]));
      out.line(element("y", static_cast<int>(l)) + " = " + v.str() + ";");
    }
    for (std::size_t l = 0; l < n; ++l) out.line(element("b", labels[l]) + " = " + element("y", static_cast<int>(l)) + ";");
    out.close();
  }

  // P D = L U at run time (lu.h): U^T w = b in column order, L^T v = w
  // backwards, and row i of the factors, the unknown perm[i], takes v_i.
  void runtime_transposed(const NewtonBlock& block, CodeWriter& out) {
    const LuPlan& plan = block.plan;
    const int m = plan.m;
    const auto lu = [&](int i, int j) { return element("lu", block.lu_offset + i * m + j); };
    uses_.factors = true;
    uses_.lu = uses_.lu || m > 1;
    out.open("");
    out.line(ctx_.pr.real() + " y[" + std::to_string(m) + "];");
    for (int j = 0; j < m; ++j) {
      std::string sum = element("b", block.unknowns[static_cast<std::size_t>(j)]);
      bool terms = false;
      for (int i = 0; i < j; ++i)
        if (plan.fill[i][j]) {
          sum += " - " + lu(i, j) + " * " + element("y", i);
          terms = true;
        }
      out.line(element("y", j) + " = " + (terms ? "(" + sum + ")" : sum) + " * " +
               element("dinv", block.row_offset + j) + ";");
    }
    for (int i = m - 1; i-- > 0;) {
      std::string sum;
      for (int j = i + 1; j < m; ++j)
        if (plan.fill[j][i]) sum += " - " + lu(j, i) + " * " + element("y", j);
      if (!sum.empty()) out.line(element("y", i) + " = " + element("y", i) + sum + ";");
    }
    for (int i = 0; i < m; ++i)
      out.line("b[" + element("perm", block.row_offset + i) + "] = " + element("y", i) + ";");
    out.close();
  }

  const EmitContext& ctx_;
  const NewtonStructure& newton_;
  const StageEquations eq_;
  TransposedSolveUses uses_;
};

}  // namespace

TransposedSolveUses emit_transposed_solve(const EmitContext& ctx, const NewtonStructure& newton, CodeWriter& out) {
  return TransposedSolve(ctx, newton).emit(out);
}

}  // namespace irkgen::codegen
