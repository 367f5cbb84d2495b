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
  LuPlan plan;                // of the diagonal block (not for identity)
  int lu_offset = 0;          // into the lu array (m*m entries)
  int row_offset = 0;         // into lu_perm and lu_dinv (m entries)
};

struct NewtonStructure {
  std::vector<NewtonBlock> blocks;  // in dependency order
  int lu_size = 0;
  int rows = 0;  // sum of the factorised blocks' sizes

  std::string describe(const model::Model& m) const;  // "{vT} {phi omega} ..."
};

NewtonStructure analyse_newton(const EmitContext& ctx);

// The value of the diagonal block's entry (row, col) (block-local) as a
// linear combination of the stage Jacobians.
std::string newton_entry(const EmitContext& ctx, const NewtonBlock& block, int row, int col);

}  // namespace irkgen::codegen
