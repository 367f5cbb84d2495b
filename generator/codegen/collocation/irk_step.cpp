// Collocation step (thesis Alg. 2.4, 4.1): the memory, the step loop's body
// and the state update; the Newton system (newton_system.h) and the
// sensitivity schemes of thesis chapter 3 (irk_sensitivities.h) emit their own
// functions.
#include "codegen/collocation/irk_step.h"

#include <algorithm>
#include <memory>

#include "codegen/collocation/irk_sensitivities.h"
#include "codegen/collocation/newton_convergence.h"
#include "codegen/collocation/newton_system.h"
#include "codegen/linalg/newton_blocks.h"
#include "codegen/print/function_split.h"
#include "codegen/step/algebraic.h"
#include "codegen/step/step_code.h"

namespace irkgen::codegen {
namespace {

class IrkEmitter {
 public:
  IrkEmitter(const EmitContext& ctx, const NewtonStructure& newton)
      : ctx_(ctx),
        newton_(newton),
        system_(ctx, newton),
        convergence_(ctx, system_),
        sensitivity_schemes_(ctx, system_) {
    if (ctx.nz() > 0) algebraic_ = std::make_unique<AlgebraicSystem>(ctx);
  }

  StepCode run() {
    StepCode code;
    const int nk = ctx_.nk();
    code.memory = irk_memory(ctx_, newton_, algebraic_.get());
    convergence_.emit_declarations(code.declarations);
    convergence_.emit_reset(code.call_start);
    if (qr() && newton_.rows > 0) code.math.push_back(graph::Op::Sqrt);
    system_.emit_functions(code.functions);
    convergence_.emit_functions(code.functions);
    sensitivity_schemes_.emit_functions(code.functions);
    advance(code.functions);
    if (extrapolates()) extrapolate_stages(code.functions);
    if (algebraic_) {
      algebraic_->emit_functions(code.functions);
      algebraic_->emit_consistency(code.before_loop);
    }

    // (A model without explicit state rows has no right-hand side to start from.)
    const bool rhs_guess = ctx_.options.first_guess == FirstGuess::Rhs &&
                           std::find(ctx_.fns.explicit_row.begin(), ctx_.fns.explicit_row.begin() + ctx_.nx(), true) !=
                               ctx_.fns.explicit_row.begin() + ctx_.nx();
    const std::string guess = rhs_guess ? std::string("k_i = f(t0, x0") + (ctx_.nz() > 0 ? ", z0" : "") +
                                              ", u) of the explicit rows (an explicit Euler predictor, thesis 2.5.1)"
                                        : "k_i = 0";
    const int extra = ctx_.options.newton_init;
    code.before_loop.comment(std::string("First step only (thesis Alg. 4.1, lines 2-6): ") + guess +
                             (ctx_.nz() > 0 ? ", Z_i = z0" : "") +
                             (solves_stages_in_sequence(ctx_)
                                  ? (extra > 0 ? "; each stage's " + std::to_string(extra) +
                                                     " extra Newton iteration(s) are in the first step's iterations."
                                               : std::string(ctx_.factorises_converged_stages()
                                                                 ? ", and M factorised there."
                                                                 : "."))
                              : extra > 0 ? ", then " + std::to_string(extra) +
                                                " extra Newton iteration(s), each with M factorised at the current K."
                                          : ", and M factorised there (no extra Newton iteration)."));
    for (int i = 0; i < ctx_.stages(); ++i)
      for (int q = 0; q < ctx_.ny(); ++q)
        code.before_loop.line(element("mem->k", i * ctx_.ny() + q) + " = " +
                              (q < ctx_.nx() ? ctx_.lit(0) : element("mem->z", q - ctx_.nx())) + ";");
    if (rhs_guess) {  // with mem->k (zero) as der(x), which the explicit rows' values do not read
      code.before_loop.open("");
      code.before_loop.line(ctx_.pr.real() + " f[" + std::to_string(ctx_.ny()) + "];");
      code.before_loop.line(values_function(ctx_.fns, ctx_.pr) + "(" +
                            model_arguments(ctx_.fns, "t0", "mem->k", "mem->x", "mem->z") + ", f);");
      for (int i = 0; i < ctx_.stages(); ++i)
        for (int q = 0; q < ctx_.nx(); ++q)
          if (ctx_.fns.explicit_row[static_cast<std::size_t>(q)])
            code.before_loop.line(element("mem->k", i * ctx_.ny() + q) + " = " + element("f", q) + ";");
      code.before_loop.close();
    }
    if (solves_stages_in_sequence(ctx_)) {
      // Each stage's extra iterations factorise its blocks first, and the
      // other schemes factorise M at every step's start: only IFT-R
      // without extra iterations needs M here.
      if (ctx_.factorises_converged_stages() && extra == 0) system_.matrix_call(code.before_loop, "t0", true);
    } else {
      for (int i = 0; i < std::max(extra, 1); ++i) {
        system_.matrix_call(code.before_loop, "t0", i == 0);
        if (i < extra)
          code.before_loop.line(std::string(ctx_.newton_check() ? "(void)" : "") +
                                (i == 0 ? system_.iteration_call("t0", "1") : system_.later_iteration_call("t0")) +
                                ";");
      }
    }
    convergence_.emit_first_step_count(code.before_loop);

    if (uses_step_history())
      code.before_loop.line(
          "{ int i; for (i = 0; i < " + std::to_string(nk * ctx_.nw()) +
          "; ++i) mem->dk[i] = " + ctx_.lit(0) + "; }  /* the first guess K does not depend on w */");

    CodeWriter& body = code.solve;
    if (!ctx_.factorises_converged_stages()) {
      body.comment("Modified Newton (thesis Alg. 2.4): M at the initial guess of this step.");
      system_.matrix_call(body, "t", false);
    }
    if (scheme() == Sensitivities::Fd && !solves_stages_in_sequence(ctx_))
      for (int i = 0; i < nk; ++i) body.line(element("mem->k_guess", i) + " = " + element("mem->k", i) + ";");
    convergence_.emit_iterations(body);
    switch (scheme()) {
      case Sensitivities::IftR:
      case Sensitivities::Ift:
        body.comment(scheme() == Sensitivities::IftR
                         ? "IFT-R (thesis 3.1.1): M at the converged stages gives this step's sensitivities and "
                           "serves the next step's Newton iterations, unless this step needed a recovery."
                         : "IFT (thesis 3.1, eq. 3.7): M evaluated and factorised again at the converged stages "
                           "for this step's sensitivities.");
        system_.matrix_call(body, "t", false);
        body.line(ctx_.name("sensitivities") + "(mem);");
        break;
      case Sensitivities::IndAd:
        body.comment("IND-AD (thesis eq. 3.12): " + std::to_string(ctx_.options.newton) +
                     " iterations on dK/dw with the M of the Newton iterations, dF at the converged stages.");
        if (ctx_.varying() > 0) body.line(ctx_.name("stage_jacobians") + "(mem, t, u, p);");
        for (int i = 0; i < ctx_.options.newton; ++i) body.line(ctx_.name("sensitivity_iteration") + "(mem);");
        break;
      case Sensitivities::Fd: body.line(ctx_.name("finite_differences") + "(mem, t, u, p);"); break;
      case Sensitivities::Adjoint:
        body.comment("--sens adjoint: M at the converged stages, kept for the backward sweep, serves the next "
                     "step's Newton iterations, unless this step needed a recovery (as IFT-R's).");
        system_.matrix_call(body, "t", false);
        break;
      case Sensitivities::None: break;
    }
    code.advance.line("status = " + ctx_.name("advance") + "(mem);");
    code.advance.line("if (status != " + ctx_.macro("STATUS_OK") + ") return status;");
    if (algebraic_) algebraic_->emit_end_point(code.advance);
    if (extrapolates()) code.next.line(ctx_.name("extrapolate_stages") + "(mem);");
    return code;
  }

 private:
  Sensitivities scheme() const { return ctx_.options.sens; }
  bool qr() const { return ctx_.options.linear_solver == LinearSolver::Qr; }
  // IND-AD and FD start a step's sensitivity iterations from the previous
  // step's dK/dw, carried over like K (thesis eq. 3.12: dK_0/dw = dh/dw).
  bool uses_step_history() const { return scheme() == Sensitivities::IndAd || scheme() == Sensitivities::Fd; }

  bool extrapolates() const { return extrapolates_stages(ctx_); }

  void advance(CodeWriter& out) const {
    const int nx = ctx_.nx(), s = ctx_.stages(), ny = ctx_.ny(), nz = ctx_.nz();
    const std::string r = ctx_.pr.real();
    std::string doc = "x_{n+1} = x_n + h sum_i b_i k_i (thesis eq. 2.15)";
    const bool update = ctx_.sensitivities() && sensitivity_schemes_.updates_in_advance();
    if (update && !ctx_.advances_sensitivities_in_solve()) doc += " and dx_{n+1}/dw = dx_n/dw + h sum_i b_i dk_i/dw";
    if (nz > 0)
      doc += ctx_.tableau.stiffly_accurate()
                 ? "; z_{n+1} = Z_s (stiffly accurate, thesis eq. 4.4)"
                 : "; z_{n+1} predicted by the polynomial through (t_n, z_n), (t_n + c_i h, Z_i) at t_{n+1} (thesis "
                   "eq. 4.10)";
    if (update) sensitivity_schemes_.emit_update(out);
    out.comment(doc + ".");
    out.line("static int " + ctx_.name("advance") + "(" + ctx_.name("memory") + "* mem)");
    out.open("");
    out.line(r + "* const x = mem->x;");
    out.line("const " + r + "* const k = mem->k;");
    emit_state_update(ctx_, "x", "k", out);
    if (update) out.line(ctx_.name("advance_sensitivities") + "(mem);");
    if (nz > 0) {
      const methods::Vector weights = methods::interpolation_weights(ctx_.tableau.c, 1);
      for (int c = 0; c < nz; ++c) {
        LinearCombination v(ctx_);
        if (ctx_.tableau.stiffly_accurate()) {
          v.add(element("k", (s - 1) * ny + nx + c));
        } else {
          v.add(weights(0), element("mem->z", c));
          for (int i = 0; i < s; ++i) v.add(weights(i + 1), element("k", i * ny + nx + c));
        }
        out.line(element("mem->z", c) + " = " + v.str() + ";");
      }
    }
    emit_finite_check(ctx_, "x", nx, out);
    if (nz > 0 && ctx_.tableau.stiffly_accurate()) emit_finite_check(ctx_, "mem->z", nz, out);
    out.line("return " + ctx_.macro("STATUS_OK") + ";");
    out.close();
    out.line("");
  }

  // array[offset + i*NY + q] = sum_j D_ij k_old[j*NY + q] for the first
  // `stages` stages.
  void extrapolate(int offset, const std::string& array, int stages, CodeWriter& out) const {
    const int s = ctx_.stages(), ny = ctx_.ny();
    for (int i = 0; i < stages; ++i)
      for (int q = 0; q < ny; ++q) {
        LinearCombination v(ctx_);
        for (int j = 0; j < s; ++j) v.add(ctx_.tableau.extrapolation(i, j), element("k_old", j * ny + q));
        out.line(element(array, offset + i * ny + q) + " = " + v.str() + ";");
      }
  }

  // The stages' extrapolation, then per direction that of dK/dw: blocks of
  // their own (each with its copy k_old) when there are directions, so that
  // a long function splits between them.
  void extrapolate_stages(CodeWriter& out) const {
    const int nk = ctx_.nk();
    const std::string r = ctx_.pr.real();
    const std::string doc =
        std::string(solves_stages_in_sequence(ctx_)
                        ? "The next step's first stage extrapolated from the continuous extension, K_1 <- sum_j D_1j "
                          "K_j (thesis eq. 2.50-2.51; the later stages start from the step's earlier stages)"
                        : "The next step's stages extrapolated from the collocation polynomial, K_i <- sum_j D_ij K_j "
                          "(thesis eq. 2.50-2.51)") +
        (uses_step_history() ? ", and so their derivatives dK/dw, the next guess of the sensitivity iterations."
                             : ".");
    std::vector<std::string> blocks;
    auto add = [&](int offset, const std::string& array) {
      CodeWriter b;
      if (array == "k") b.line(r + "* const k = mem->k;");
      b.line(r + " k_old[" + std::to_string(nk) + "];");
      for (int i = 0; i < nk; ++i) b.line(element("k_old", i) + " = " + element(array, offset + i) + ";");
      // (Stages solved in sequence start from the step's earlier stages:
      // only the first stage's K is extrapolated, every stage's dK/dw.)
      extrapolate(offset, array, array == "k" && solves_stages_in_sequence(ctx_) ? 1 : ctx_.stages(), b);
      blocks.push_back(b.str());
    };
    add(0, "k");
    if (uses_step_history())
      for (int w = 0; w < ctx_.nw(); ++w)
        if (ctx_.fns.direction_used(w)) add(w * nk, "mem->dk");
    if (blocks.size() > 1)
      for (std::string& block : blocks) {
        CodeWriter braced;
        braced.open("");
        braced.block(block);
        braced.close();
        block = braced.str();
      }
    emit_statement_function(doc, ctx_.name("extrapolate_stages"), "(" + ctx_.name("memory") + "* mem)", "(mem)",
                            blocks, ctx_.options.max_function_lines, ctx_.pr, out);
  }

  const EmitContext& ctx_;
  const NewtonStructure& newton_;
  NewtonSystem system_;
  NewtonConvergence convergence_;
  SensitivitySchemes sensitivity_schemes_;
  std::unique_ptr<AlgebraicSystem> algebraic_;  // DAEs only
};

}  // namespace

std::vector<MemoryMember> irk_memory(const EmitContext& ctx, const NewtonStructure& newton,
                                     const AlgebraicSystem* algebraic) {
  const bool qr = ctx.options.linear_solver == LinearSolver::Qr;
  const int nk = ctx.nk();
  std::vector<MemoryMember> memory = {
      {"real", "x", ctx.nx(), "state x_n at the start of the current step"},
      {"real", "k", nk, ctx.nz() == 0 ? "stage derivatives k_i (thesis eq. 2.15): k[i*NX + r]"
                                      : "stage unknowns K_i = (k_i, Z_i) (thesis 4.1.2): k[i*(NX+NZ) + r], "
                                        "der(x) for r < NX, z after"},
  };
  if (ctx.nz() > 0) memory.push_back({"real", "z", ctx.nz(), "algebraic state z_n"});
  if (newton.rows > 0) {
    memory.push_back({"real", "lu", newton.lu_size,
                      std::string(qr ? "Householder QR factors (R above the diagonal, reflectors below, tau on it)"
                                     : "LU factors") +
                          " of the diagonal blocks of M = dF/dK, block-triangular over " + newton.describe(ctx.model) +
                          " ({} factorised here, () at generation time, [] identity)"});
    if (!qr) memory.push_back({"int", "lu_perm", newton.rows, "row permutations: K index of each factor row"});
    memory.push_back({"real", "lu_dinv", newton.rows, std::string("reciprocals of the diagonals of ") + (qr ? "R" : "U")});
  }
  if (ctx.varying() > 0)
    memory.push_back({"real", "jac", ctx.stages() * ctx.varying(),
                      std::string("varying entries of df/d") + (ctx.fns.ode_form ? "(x, u, p)" : "(x, u, p, xdot, z)") +
                          " at each stage: jac[i*" + std::to_string(ctx.varying()) + " + slot]"});
  if (ctx.sensitivities()) {
    memory.push_back(sensitivity_member(ctx));
    const bool advance_recovers = ctx.advances_sensitivities_in_solve() &&
                                  std::any_of(newton.blocks.begin(), newton.blocks.end(),
                                              [&](const NewtonBlock& b) { return folds_eliminated_rows(ctx, b); });
    memory.push_back({"real", "dk", nk * ctx.nw(),
                      std::string("dK/dw, column-major: dk[w*NK + k index]") +
                          (advance_recovers ? "; the step's scratch: the eliminated rows of a block whose recovery "
                                              "the advance of dx/dw takes hold their right-hand sides"
                                            : "")});
    if (ctx.nz() > 0) memory.push_back({"real", "sens_z", ctx.nz() * ctx.nw(), "dz_n/dw, row-major: sens_z[r*NW + w]"});
  }
  if (ctx.options.sens == Sensitivities::IndAd && ctx.varying() > 0)
    memory.push_back({"real", "jac_sens", ctx.stages() * ctx.varying(),
                      "the varying entries of jac at the converged stages, for the IND-AD iterations"});
  if (ctx.options.sens == Sensitivities::Fd)
    memory.push_back(solves_stages_in_sequence(ctx)
                         ? MemoryMember{"real", "k_ref", nk,
                                        "the perturbed iterations from the converged K at the nominal inputs, from "
                                        "which the difference quotients are taken"}
                         : MemoryMember{"real", "k_guess", nk,
                                        "the step's initial guess of K, where the perturbed iterations start"});
  if (algebraic) algebraic->add_memory(memory);
  add_newton_diagnostics(ctx, memory);
  return memory;
}

StepCode emit_irk(const EmitContext& ctx, const NewtonStructure& newton) { return IrkEmitter(ctx, newton).run(); }

}  // namespace irkgen::codegen
