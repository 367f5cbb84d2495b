// Block-triangular structure of the Newton matrix M = dF/dK (thesis eq. 4.5;
// M = I - h A (x) df/dx for an explicit ODE, eq. 2.48).
//
// The stage unknowns q (der(x_q), then z) are paired with the rows that
// determine them (the model's index-1 matching) and grouped into the strongly
// connected components of "row q contains unknown c", in dependency order.
// Ordering the stage unknowns by component makes M block lower triangular:
// only the diagonal blocks (one per component, all stages of its unknowns;
// one per component and stage for a diagonally implicit method, whose a is
// lower triangular: the NX x NX matrix I - h gamma df/dx of each stage)
// need an LU factorisation with partial pivoting; the blocks below the
// diagonal enter the solve as substitutions. An explicit row whose unknown
// nothing else in its block depends on has the identity as its block. This
// is the fill-free equivalent of pivoting over the whole matrix for the
// structure irkgen knows at generation time.
//
// Inside a run-time block, the rows E whose entries in the block's unknowns
// are all constant (der(q) = v, linear subsystems) are eliminated at
// generation time (--structure eliminate). With the block's other unknowns R,
//   [M_EE M_ER; M_RE M_RR] [y_E; y_R] = [b_E; b_R],
// M_EE and M_ER are constant, so C = M_EE^-1 M_ER is computed here and the
// run-time matrix is the Schur complement S = M_RR - M_RE C, whose entries
// are linear combinations of the stage Jacobians like M's own. A solve is
//   b_E := M_EE^-1 b_E,  S y_R = b_R - M_RE b_E,  y_E = b_E - C y_R,
// so the sensitivities of IFT-R go through the same reduced factorisation.
// The unknowns of such a block are then ordered by fill_reducing_order (lu.h)
// when that gives a factorisation of fewer multiply-adds.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "codegen/context/options.h"
#include "codegen/linalg/lu.h"
#include "codegen/linalg/qr.h"
#include "codegen/model_code/model_functions.h"
#include "methods/tableau.h"
#include "model/model.h"

namespace irkgen::codegen {

// The stage equations F(K) = 0 of one step whose Jacobian M = dF/dK this
// file splits into blocks: the model's functions, the method's coefficients
// and the step size (an EmitContext's model, fns, tableau and h).
struct StageEquations {
  const model::Model& model;
  const ModelFunctions& fns;
  const methods::Tableau& tableau;
  long double h;

  int stages() const { return tableau.stages(); }
  int ny() const { return fns.ny(); }
  // a is lower triangular: a component's stages form blocks of their own.
  bool blocks_per_stage() const { return tableau.is_diagonally_implicit(); }
};

// The rows of a run-time block eliminated at generation time.
struct Elimination {
  std::vector<int> members;   // their unknowns q, ascending
  std::vector<int> unknowns;  // their stage unknowns i*NY + q, stage-major
  bool identity = false;      // M_EE = I (der(q) = v): nothing to solve with it
  ConstantLu lu;              // M_EE's factors otherwise
  // C = M_EE^-1 M_ER: row per eliminated stage unknown, column per reduced one.
  std::vector<std::vector<long double>> recovery;
  bool empty() const { return members.empty(); }
};

struct NewtonBlock {
  std::vector<int> members;   // the component's unknowns q, ascending
  std::vector<int> stages;    // the stages of its unknowns: all, or one (StageEquations::blocks_per_stage)
  std::vector<int> reduced;   // the members factorised: all but the eliminated ones
  // The stage unknowns i*NY + q of `reduced` in the order factorised:
  // stage-major, or by fill_reducing_order where that fills less.
  std::vector<int> unknowns;
  Elimination eliminated;     // run-time blocks
  bool identity = false;      // diagonal block is I: nothing to factorise
  bool constant = false;      // entries known at generation time: factorised there
  ConstantLu constant_lu;     // constant blocks
  bool householder = false;   // run-time blocks: factorised by QR, else by LU
  LuPlan plan;                // run-time LU blocks
  QrPlan qr;                  // run-time QR blocks
  // With NewtonStructure::one_jacobian, a later stage's block of the same
  // component and gamma: it reads that block's factors (lu_offset is its),
  // and its own row permutation and reciprocals are copies.
  int shares_factors_of = -1;
  int lu_offset = 0;          // run-time blocks: into the lu array (m*m entries)
  int row_offset = 0;         // run-time blocks: into lu_perm and lu_dinv (m entries)

  bool runtime() const { return !identity && !constant; }
  // Whether unknown q of stage i is one of the block's.
  bool holds(int i, int q) const {
    return std::find(stages.begin(), stages.end(), i) != stages.end() &&
           std::find(members.begin(), members.end(), q) != members.end();
  }
  int size() const { return householder ? qr.m : plan.m; }
  // Where the run-time factorisation reads and writes: M is stored there.
  const Pattern& fill() const { return householder ? qr.fill : plan.fill; }
};

struct NewtonStructure {
  std::vector<NewtonBlock> blocks;  // in dependency order
  // A diagonally implicit method whose M serves only the Newton iterations
  // (--sens none, ind-ad, fd): df/dx is evaluated once per matrix, at the
  // last stage, so the stages' blocks I - h gamma df/dx are one matrix,
  // factorised once (the IFT schemes and the adjoint need each stage's own).
  bool one_jacobian = false;
  int lu_size = 0;
  int rows = 0;  // sum of the run-time blocks' sizes

  // "[uT] (vT) {omega; phi eliminated} ...": [] identity, () constant, {} run time
  std::string describe(const model::Model& m) const;
};

// Throws std::invalid_argument if a constant block is singular.
NewtonStructure analyse_newton(const StageEquations& eq, const Options& options);

// The terms of M's entry (stage i, row q; stage j, unknown c): calls
// term(coefficient, entry) for each Jacobian entry it contains, with entry
// nullptr for the constant 1 of an explicit row's own k_q (F_q = k_q - f_q).
template <class Term>
void newton_terms(const StageEquations& eq, int i, int j, int q, int c, Term term) {
  const ModelFunctions& f = eq.fns;
  const long double sign = f.sign(q);
  if (c >= f.nx) {
    if (i == j)
      if (const ModelFunctions::Entry* e = f.entry(q, f.z_column(c - f.nx))) term(sign, e);
    return;
  }
  if (i == j && q == c && f.explicit_row[static_cast<std::size_t>(q)]) term(1.0L, nullptr);
  if (i == j)
    if (const ModelFunctions::Entry* e = f.entry(q, f.xdot_column(c))) term(sign, e);
  if (eq.tableau.a(i, j) != 0)
    if (const ModelFunctions::Entry* e = f.entry(q, c)) term(sign * eq.h * eq.tableau.a(i, j), e);
}

// The run-time block's entry (row, col) (block-local, over its reduced
// unknowns): M's, less M_RE C with eliminated rows, as a combination of the
// stage Jacobian's entries, each once and in the order of its first
// appearance, and a constant part.
struct Combination {
  std::vector<std::pair<const ModelFunctions::Entry*, long double>> terms;
  long double constant = 0;
};
Combination combine(const StageEquations& eq, const NewtonBlock& block, int row, int col);
// The multiply-adds of the run-time block's assembly, every entry of its fill.
long assembly_terms(const StageEquations& eq, const NewtonBlock& block);

// "{phi omega}": the block's unknowns (states for der(x), algebraic states);
// "{omega; phi eliminated}" with eliminated rows.
std::string block_name(const model::Model& m, const NewtonBlock& block);

}  // namespace irkgen::codegen
