// M^T y = b in place through the factors of M's blocks (linalg/newton_blocks.h),
// for the adjoint sweep: M is block lower triangular, so M^T is block upper
// triangular and its blocks are solved in reverse dependency order, each
// after the couplings to the blocks solved before it (M_CB^T y_C for the
// later blocks C), with its diagonal block transposed:
//   identity: nothing;  constant: D^-T b, its inverse computed here;
//   run time: U^T w = b, L^T v = w, y = P^T v with the LU factors of P D = L U
//     (with --linear-solver qr: R^T w = b, y = Q w);
//   with eliminated rows E (newton_blocks.h: S = M_RR - M_RE C),
//     b_R -= C^T b_E,  S^T y_R = b_R,  b_E -= M_RE^T y_R,  y_E = M_EE^-T b_E.
#pragma once

#include "codegen/context/emit_context.h"
#include "codegen/linalg/newton_blocks.h"
#include "codegen/print/code_writer.h"

namespace irkgen::codegen {

// What the solve's code reads besides b (the arrays lu, perm, dinv, jac of
// one step's factors and stage Jacobians).
struct TransposedSolveUses {
  bool lu = false;
  bool factors = false;  // perm and dinv
  bool jac = false;
};

TransposedSolveUses emit_transposed_solve(const EmitContext& ctx, const NewtonStructure& newton, CodeWriter& out);

}  // namespace irkgen::codegen
