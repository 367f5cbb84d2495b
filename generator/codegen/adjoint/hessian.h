// --hessian: mem->hess = lambda^T d^2 (x(T), z(T), y)/dw^2, w = (x0, u, p), the
// symmetric NW x NW matrix as its packed lower triangle,
// hess[w1*(w1+1)/2 + w2] for w2 <= w1.
//
// Symmetric forward-backward propagation (Quirynen, Gros, Diehl: symmetric
// Hessian propagation, J. Process Control 2017): the Lagrangian
// lambda^T x_N - sum_n mu_n^T F_n(K_n; x_n, u, p) of the discrete scheme has
//   d^2/dw^2 = -sum_n sum_i V_ni^T (sum_q mu_niq dF_niq^2) V_ni,
// with mu_n the adjoint sweep's multipliers (M^T mu = h (b (x) lambda)), the
// stage equations' second derivatives those of the model at the converged
// stages (x_{n+1} = x_n + h sum b_i k_i is linear), and V_ni = d(X_i, u, p,
// k_i, Z_i)/dw from the IFT-R forward sensitivities: dX_i/dw = dx_n/dw +
// h sum_j a_ij dk_j/dw. The forward pass keeps, per step and stage, the model's
// varying second derivatives and the rows of V_ni they read; the sweep adds
// V^T S V, S = -sum_q mu_q sign_q d^2 f_q, with S's sparsity and V's
// structural pattern unrolled, the lower triangle only (step/second_order.h).
// Nothing is solved beyond the forward IFT-R directions and the adjoint's
// transposed solve. An explicit method's stages take the sweep's kbar_i as
// multipliers; a Gauss method's DAE adds its end-point correction's term
// (emit_end_point); the output groups' seeds add theirs in the forward pass
// (outputs/continuous_output.h).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "codegen/context/emit_context.h"
#include "codegen/model_code/second_derivatives.h"
#include "codegen/print/code_writer.h"
#include "codegen/step/step_code.h"

namespace irkgen::codegen {

class HessianCode {
 public:
  HessianCode(const EmitContext& ctx, const SecondDerivatives& d2);

  // Reals the forward pass keeps over all steps.
  long kept_values() const;
  // mem->hess and the kept arrays.
  void add_memory(std::vector<MemoryMember>& memory) const;
  // P_ode_hess and P_hessian_keep into `functions`, and the keep call at the
  // end of the step's solve, where mem->x, mem->k, mem->sens and mem->dk
  // hold x_n, the converged stages and their derivatives; returns the
  // multiply-add terms it printed.
  long add_forward(StepCode& step) const;

  // P_adjoint_step's part: its parameters ("const real* v, ..., " or ""),
  // the sweep's arguments for them, the casts when it returns early, and
  // its statements with mu in mu[i*NY + q] (adding the terms it prints
  // to *counted).
  std::string step_parameters() const;
  std::string step_arguments() const;
  std::string unused_parameters() const;
  void emit_step(const std::string& mu, CodeWriter& out, long* counted = nullptr) const;
  // One stage's term, in a block, with mu_iq the C expression mu(q): an
  // implicit step's multipliers, an explicit step's kbar_i (its Lagrangian
  // weights kbar_iq f_q have the implicit rows' -mu_iq sign_q = mu_iq);
  // adds the terms it prints to *counted.
  void emit_stage(int stage, const std::function<std::string(int)>& mu, CodeWriter& out,
                  long* counted = nullptr) const;
  // With a Gauss method's end-point correction of z(T) (step/algebraic.h):
  // the term V^T (-sum_q nu_q d^2 g_q) V of 0 = g(T, x(T), z(T), u, p) with
  // N^T nu = lambda_z in nu[], V = d(x(T), u, p, z(T))/dw from mem->sens and
  // mem->sens_z, at mem->x and mem->z.
  void emit_end_point(const std::string& nu, CodeWriter& out) const;

  // What the code above adds to a call, for the budgets (budget/): its
  // source bytes, its multiply-add terms (printed, and executed per step)
  // and the second derivatives' operations per step.
  struct Cost {
    long source_bytes = 0, terms = 0, flops_per_step = 0;
  };
  Cost cost() const;

 private:
  // P_hessian_keep's statements after its declarations; counts the
  // multiply-add terms it prints into `terms`.
  void emit_keep_stages(CodeWriter& out, long& terms) const;
  // d(column c of stage i's arguments)/dw_w: a C expression of the kept v,
  // "1" for a direction's own column (u, p), or "" for a structural zero.
  std::string argument_derivative(int stage, int column, int w) const;
  bool nonzero_derivative(int column, int w) const;
  std::string forward_derivative(int stage, int column, int w) const;  // from mem->sens and mem->dk
  int stored_index(int column) const;  // among stored_, or -1 for u and p
  int kept_per_step() const;
  int d2_per_step() const { return ctx_.stages() * d2_.varying; }

  const EmitContext& ctx_;
  const SecondDerivatives& d2_;
  std::vector<int> stored_;  // the columns whose derivatives the forward pass keeps (x, der(x), z)
};

}  // namespace irkgen::codegen
