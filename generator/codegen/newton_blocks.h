// Block-triangular structure of the Newton matrix M = I - h A (x) df/dx.
//
// States are grouped into the strongly connected components of df/dx's
// dependency graph, in dependency order. Ordering the stage unknowns by
// component makes M block lower triangular: only the diagonal blocks (one
// per component, all stages of its states) need an LU factorisation with
// partial pivoting; the blocks below the diagonal enter the solve as
// substitutions. Components whose states do not depend on each other have
// the identity as their diagonal block. This is the fill-free equivalent of
// pivoting over the whole matrix for the structure irkgen knows at
// generation time.
#pragma once

#include <string>
#include <vector>

#include "codegen/emit_context.h"
#include "codegen/lu.h"

namespace irkgen::codegen {

struct NewtonBlock {
  std::vector<int> states;    // the component's states, ascending
  std::vector<int> unknowns;  // its stage unknowns i*NX + r, stage-major
  bool identity = false;      // diagonal block is I: nothing to factorise
  bool constant = false;      // entries known at generation time: factorised there
  ConstantLu constant_lu;     // constant blocks
  LuPlan plan;                // run-time blocks
  int lu_offset = 0;          // run-time blocks: into the lu array (m*m entries)
  int row_offset = 0;         // run-time blocks: into lu_perm and lu_dinv (m entries)

  bool runtime() const { return !identity && !constant; }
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

// The value of the diagonal block's entry (row, col) (block-local) as a
// linear combination of the stage Jacobians.
std::string newton_entry(const EmitContext& ctx, const NewtonBlock& block, int row, int col);

// "{phi omega}": the block's states.
std::string block_name(const model::Model& m, const NewtonBlock& block);

}  // namespace irkgen::codegen
