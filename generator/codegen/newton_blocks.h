// Block-triangular structure of the Newton matrix M = dF/dK (thesis eq. 4.5;
// M = I - h A (x) df/dx for an explicit ODE, eq. 2.48).
//
// The stage unknowns q (der(x_q), then z) are paired with the rows that
// determine them (the model's index-1 matching) and grouped into the strongly
// connected components of "row q contains unknown c", in dependency order.
// Ordering the stage unknowns by component makes M block lower triangular:
// only the diagonal blocks (one per component, all stages of its unknowns)
// need an LU factorisation with partial pivoting; the blocks below the
// diagonal enter the solve as substitutions. An explicit row whose unknown
// nothing else in its block depends on has the identity as its block. This
// is the fill-free equivalent of pivoting over the whole matrix for the
// structure irkgen knows at generation time.
#pragma once

#include <string>
#include <vector>

#include "codegen/emit_context.h"
#include "codegen/lu.h"
#include "codegen/qr.h"

namespace irkgen::codegen {

struct NewtonBlock {
  std::vector<int> members;   // the component's unknowns q, ascending
  std::vector<int> unknowns;  // its stage unknowns i*NY + q, stage-major
  bool identity = false;      // diagonal block is I: nothing to factorise
  bool constant = false;      // entries known at generation time: factorised there
  ConstantLu constant_lu;     // constant blocks
  bool householder = false;   // run-time blocks: factorised by QR, else by LU
  LuPlan plan;                // run-time LU blocks
  QrPlan qr;                  // run-time QR blocks
  int lu_offset = 0;          // run-time blocks: into the lu array (m*m entries)
  int row_offset = 0;         // run-time blocks: into lu_perm and lu_dinv (m entries)

  bool runtime() const { return !identity && !constant; }
  int size() const { return householder ? qr.m : plan.m; }
  // Where the run-time factorisation reads and writes: M is stored there.
  const Pattern& fill() const { return householder ? qr.fill : plan.fill; }
};

struct NewtonStructure {
  std::vector<NewtonBlock> blocks;  // in dependency order
  int lu_size = 0;
  int rows = 0;  // sum of the run-time blocks' sizes

  // "[uT] (vT) {phi omega} ...": [] identity, () constant, {} run time
  std::string describe(const model::Model& m) const;
};

// Throws std::invalid_argument if a constant block is singular.
NewtonStructure analyse_newton(const EmitContext& ctx);

// The terms of M's entry (stage i, row q; stage j, unknown c): calls
// term(coefficient, entry) for each Jacobian entry it contains, with entry
// nullptr for the constant 1 of an explicit row's own k_q (F_q = k_q - f_q).
template <class Term>
void newton_terms(const EmitContext& ctx, int i, int j, int q, int c, Term term) {
  const ModelFunctions& f = ctx.fns;
  const long double sign = f.sign(q);
  if (c >= f.nx) {
    if (i == j)
      if (const ModelFunctions::Entry* e = f.entry(q, f.z_column(c - f.nx))) term(sign, e);
    return;
  }
  if (i == j && q == c && f.explicit_row[static_cast<std::size_t>(q)]) term(1.0L, nullptr);
  if (i == j)
    if (const ModelFunctions::Entry* e = f.entry(q, f.xdot_column(c))) term(sign, e);
  if (ctx.tableau.a(i, j) != 0)
    if (const ModelFunctions::Entry* e = f.entry(q, c)) term(sign * ctx.h * ctx.tableau.a(i, j), e);
}

// The value of the diagonal block's entry (row, col) (block-local) as a
// linear combination of the stage Jacobians.
std::string newton_entry(const EmitContext& ctx, const NewtonBlock& block, int row, int col);

// "{phi omega}": the block's unknowns (states for der(x), algebraic states).
std::string block_name(const model::Model& m, const NewtonBlock& block);

}  // namespace irkgen::codegen
