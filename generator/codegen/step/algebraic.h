// The algebraic states' own Newton system, N = dg/dz at (t, x, z) (thesis
// Alg. 4.1, lines 11-19): consistency of z0 before the first step, the
// end-point correction 0 = g(t_{n+1}, x_{n+1}, z_{n+1}) (eq. 4.3d) of methods
// that are not stiffly accurate, and dz_{n+1}/dw (eq. 4.17).
#pragma once

#include <vector>

#include "codegen/context/emit_context.h"
#include "codegen/linalg/lu.h"
#include "codegen/step/step_code.h"

namespace irkgen::codegen {

// The structural nonzeros of N = dg/dz.
Pattern algebraic_pattern(const ModelFunctions& f);

class AlgebraicSystem {
 public:
  // Throws std::invalid_argument if N is constant and singular.
  explicit AlgebraicSystem(const EmitContext& ctx);

  void add_memory(std::vector<MemoryMember>& memory) const;
  // static P_alg_matrix, P_alg_newton, P_consistent_z and, with
  // sensitivities and an end-point correction, P_alg_sensitivities (with
  // --sens adjoint P_alg_adjoint).
  void emit_functions(CodeWriter& out) const;
  // Statements making mem->z consistent at t0 (a status on failure).
  void emit_consistency(CodeWriter& out) const;
  // Statements after the step's x_{n+1} and predicted z_{n+1}: the
  // --alg-newton iterations and the sensitivities. `t` is the step's start.
  void emit_end_point(CodeWriter& out) const;
  // Whether the step ends with the correction (the method is not stiffly accurate).
  bool corrects_end_point() const;

 private:
  void emit_matrix(CodeWriter& out) const;
  void emit_newton(CodeWriter& out) const;
  void emit_sensitivities(CodeWriter& out) const;
  void emit_solve(CodeWriter& out) const;  // N b = b in place
  // "{" and pointers to N's run-time factors, as a solve of them reads them.
  void open_factors(CodeWriter& out) const;
  // --sens adjoint with the end-point correction: P_alg_adjoint(mem, adj),
  // the seed of z(T) through N^T and dg at the last corrected point (with
  // --hessian P_alg_adjoint(mem, adj, nu), nu its N^T nu = lambda_z too).
  void emit_adjoint(CodeWriter& out) const;
  // With `full`, dg/d(x, u, p) too (what the sensitivities read), else N's
  // entries only (a Newton iteration's): nothing when N is constant.
  void matrix_call(CodeWriter& out, const std::string& t, bool full) const;
  // Whether P_alg_matrix chooses between the two (P_alg_jac_z exists).
  bool chooses_entries() const { return n_varying_ > 0 && n_varying_ < varying_; }

  const EmitContext& ctx_;
  int varying_ = 0;     // varying Jacobian entries of the algebraic rows
  int n_varying_ = 0;   // ... of them in N = dg/dz
  bool constant_ = false;  // N known at generation time
  ConstantLu constant_lu_;
  LuPlan plan_;
  std::vector<int> labels_;  // 0 .. NZ-1
};

}  // namespace irkgen::codegen
