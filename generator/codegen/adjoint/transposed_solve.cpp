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
      if (block.shares_factors_of >= 0)
        throw std::logic_error("the adjoint's transposed solve takes blocks with factors of their own");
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
      emit_constant_transposed_solve(block.constant_lu, block.unknowns, ctx_.pr, out);
      return;
    }
    const Elimination& el = block.eliminated;
    for (std::size_t c = 0; c < block.unknowns.size() && !el.empty(); ++c) {  // b_R -= C^T b_E
      LinearCombination v(ctx_);
      v.add(element("b", block.unknowns[c]));
      for (std::size_t k = 0; k < el.unknowns.size(); ++k) v.add(-el.recovery[k][c], element("b", el.unknowns[k]));
      out.line(element("b", block.unknowns[c]) + " = " + v.str() + ";");
    }
    uses_.factors = true;
    uses_.lu = uses_.lu || block.size() > 1;
    if (block.householder)
      emit_qr_transposed_solve(block.qr, block.lu_offset, block.row_offset, block.unknowns, ctx_.pr, out);
    else
      emit_lu_transposed_solve(block.plan, block.lu_offset, block.row_offset, block.unknowns, ctx_.pr, out);
    if (el.empty()) return;
    for (int e : el.unknowns) {  // b_E -= M_RE^T y_R
      LinearCombination v(ctx_);
      v.add(element("b", e));
      bool any = false;
      for (int rr : block.unknowns) any = subtract_entry(rr, e, v) || any;
      if (any) out.line(element("b", e) + " = " + v.str() + ";");
    }
    if (!el.identity) emit_constant_transposed_solve(el.lu, el.unknowns, ctx_.pr, out);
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
