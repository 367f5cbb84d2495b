#include "codegen/collocation/newton_convergence.h"

#include <algorithm>
#include <string>

#include "codegen/collocation/newton_system.h"

namespace irkgen::codegen {

long double newton_tolerance(const EmitContext& ctx) {
  if (ctx.options.newton_tol > 0) return ctx.options.newton_tol;
  return ctx.pr.precision() == Precision::Single ? 1e-3L : 1e-5L;
}

void add_newton_diagnostics(const EmitContext& ctx, std::vector<MemoryMember>& memory) {
  const bool staged = solves_stages_in_sequence(ctx);
  memory.push_back({"long", "newton_iterations", 1,
                    std::string(staged ? "Newton iterations of the last call's stages (each on one stage)"
                                       : "Newton iterations of the last call") +
                        ", the first step's extra ones and the recoveries' included",
                    true});
  memory.push_back({"long", "newton_recovered", 1,
                    std::string(staged ? "stages" : "steps") +
                        " of the last call whose iterations had not converged (NEWTON_TOL) and converged after a "
                        "recovery (NEWTON_RECOVER)",
                    true});
  memory.push_back({"real", "newton_theta2_max", 1,
                    "the square of the largest contraction rate theta = |delta_k| / |delta_k-1| of the last call's "
                    "steps whose last correction was above NEWTON_FLOOR (1 when a step's corrections did not shrink; 0 "
                    "with --newton 1, which measures none)",
                    true});
}

void emit_newton_macros(const EmitContext& ctx, CodeWriter& out) {
  if (!ctx.newton_check()) return;
  const long double floor = std::max(newton_tolerance(ctx) / 100, 100 * ctx.epsilon());
  out.line("");
  out.comment("A step's Newton iterations have converged when the estimated remaining error theta / (1 - theta) "
              "|delta_k| (Hairer and Wanner IV.8, eq. 8.10) is at most NEWTON_TOL, sizes relative to 1 + |K| "
              "(|delta|^2 / (1 + |K|^2) is what " + ctx.name("newton_iteration") + " returns), or when |delta_k|^2 is "
              "at most NEWTON_FLOOR: (NEWTON_TOL / 100)^2, below which the remaining error is within NEWTON_TOL for "
              "any theta up to 0.99, or (100 epsilon)^2 when larger, so that rounding noise, whose theta is about "
              "1, counts as converged.");
  out.line("#define " + ctx.macro("NEWTON_TOL") + " " + ctx.lit(newton_tolerance(ctx)));
  out.line("#define " + ctx.macro("NEWTON_FLOOR") + " " + ctx.lit(floor * floor));
  // A step's own factorisations: IFT-R's and the adjoint's at the converged
  // stages (which the next step's iterations reuse) and, after a recovered
  // step, at its initial guess; IFT's at the initial guess and at the converged stages; the other
  // schemes' at the initial guess.
  const Sensitivities scheme = ctx.options.sens;
  const int factorisations = scheme == Sensitivities::Ift || ctx.factorises_converged_stages() ? 2 : 1;
  if (solves_stages_in_sequence(ctx))
    out.comment("A stage whose iterations have not converged refactorises its blocks of M at its current iterate "
                "and iterates again, at most NEWTON_RECOVER times (--newton-recover); then STATUS_NEWTON. Worst case "
                "per implicit stage of a step: NEWTON + NEWTON_RECOVER iterations and NEWTON_RECOVER "
                "factorisations, besides the step's " + std::to_string(factorisations) + " of M.");
  else
    out.comment("A step that has not converged refactorises M at its current iterate and iterates again, at most "
                "NEWTON_RECOVER times (--newton-recover); then STATUS_NEWTON. Worst case per step: NEWTON + "
                "NEWTON_RECOVER iterations and " + std::to_string(factorisations) +
                " + NEWTON_RECOVER factorisations of M.");
  out.line("#define " + ctx.macro("NEWTON_RECOVER") + " " + std::to_string(ctx.options.newton_recover));
  if (ctx.options.newton_recover < 2) return;
  out.comment("After its first full Newton iteration, a recovery keeps the factors of M and only iterates while "
              "the last iteration contracted by theta^2 at most NEWTON_REUSE (theta <= 0.1): a modified iteration "
              "then cuts the error at least about tenfold for the price of an iteration instead of a "
              "factorisation and an iteration (Hairer and Wanner IV.8 keep the Jacobian while theta is small).");
  out.line("#define " + ctx.macro("NEWTON_REUSE") + " " + ctx.lit(0.01L));
}

void NewtonConvergence::emit_functions(CodeWriter& out) const {
  if (!checked()) return;
  const std::string r = ctx_.pr.real(), mem = ctx_.name("memory");
  out.comment("Whether the iterations have converged, from their last two squared corrections q = |delta|^2 / "
              "(1 + |K|^2); records theta^2 = q_last / q_previous. theta / (1 - theta) |delta| <= NEWTON_TOL is "
              "tested as 4 theta^2 q_last <= NEWTON_TOL^2 (1 - theta^2)^2, without a square root: 1 - theta >= "
              "(1 - theta^2) / 2, so the test is stricter by at most a factor of 2. A NaN never converges (tested "
              "on its bits first, so that -ffast-math cannot fold it).");
  out.line("static int " + ctx_.name("newton_converged") + "(" + mem + "* mem, " + r + " q_previous, " + r +
           " q_last)");
  out.open("");
  out.line(r + " rate;");
  out.line("if (" + ctx_.pr.nonfinite_condition({"q_last"}) + ") return 0;");
  out.line("if (q_last <= " + ctx_.macro("NEWTON_FLOOR") + ") return 1;");
  out.open("if (!(q_last < q_previous))");
  out.line("mem->newton_theta2_max = " + ctx_.lit(1) + ";");
  out.line("return 0;");
  out.close();
  out.line("rate = q_last / q_previous;");
  out.line("if (rate > mem->newton_theta2_max) mem->newton_theta2_max = rate;");
  out.line("return " + ctx_.lit(4) + " * rate * q_last <= " + ctx_.macro("NEWTON_TOL") + " * " +
           ctx_.macro("NEWTON_TOL") + " * (" + ctx_.lit(1) + " - rate) * (" + ctx_.lit(1) + " - rate);");
  out.close();
  out.line("");
  if (!recovers()) return;
  // --worst-path takes every recovery whatever the corrections: no test of
  // convergence or of NEWTON_REUSE until the last.
  const bool worst = ctx_.options.worst_path;
  const int recoveries = ctx_.options.newton_recover;
  const bool staged = solves_stages_in_sequence(ctx_);
  const std::string what = staged ? "stage" : "step", matrix = staged ? "its blocks of M" : "M";
  out.comment(worst ? "--worst-path: all NEWTON_RECOVER recoveries of every " + what + ", each with " + matrix +
                          " evaluated and factorised at the current iterate and one iteration, whatever the "
                          "corrections; then the " + what + " counts as converged unless its last correction is not "
                          "finite."
                    : "Bounded recovery of a " + what + " whose iterations have not converged: at most NEWTON_RECOVER "
                          "times, " + matrix + " evaluated and factorised at the current iterate, then one iteration "
                          "(full Newton: quadratic convergence near the solution), until " +
                          ctx_.name("newton_converged") +
                          (recoveries > 1 ? "; after the first, the factors are kept while the last full Newton "
                                            "iteration contracted by theta^2 <= NEWTON_REUSE"
                                          : "") +
                          ". Unrolled: the step loop stays the only loop. A non-finite correction is not recovered.");
  out.line("static int " + ctx_.name("newton_recover") + "(" + mem + "* mem, " + r + " t, const " + r +
           "* u, const " + r + "* p, " + r + " q_last" + (staged ? ", int stage)" : ")"));
  out.open("");
  out.line("int status;");
  out.line(r + (recoveries > 1 && !worst ? " q, q_previous;" : " q;"));
  out.line("if (" + ctx_.pr.nonfinite_condition({"q_last"}) + ") return " + ctx_.macro("STATUS_NEWTON") + ";");
  for (int recovery = 1; recovery <= recoveries; ++recovery) {
    out.comment("Recovery " + std::to_string(recovery) + " of " + std::to_string(recoveries) + ".");
    const bool may_reuse = recovery > 1 && !worst;
    if (may_reuse) out.open("if (!(q_last <= " + ctx_.macro("NEWTON_REUSE") + " * q_previous))");
    if (staged)
      system_.stage_matrix_call(out, "t", "stage");
    else
      system_.matrix_call(out, "t", false);
    if (may_reuse) out.close();
    out.line("q = " + (staged ? system_.stage_iteration_call("t", "stage") : system_.later_iteration_call("t")) + ";");
    out.line("++mem->newton_iterations;");
    if (!worst) {
      out.open("if (" + ctx_.name("newton_converged") + "(mem, q_last, q))");
      out.line("++mem->newton_recovered;");
      out.line("return " + ctx_.macro("STATUS_OK") + ";");
      out.close();
    }
    if (recovery == recoveries) break;
    out.line("if (" + ctx_.pr.nonfinite_condition({"q"}) + ") return " + ctx_.macro("STATUS_NEWTON") + ";");
    if (worst) continue;
    out.line("q_previous = q_last;");
    out.line("q_last = q;");
  }
  if (worst) {
    out.line("if (" + ctx_.pr.nonfinite_condition({"q"}) + ") return " + ctx_.macro("STATUS_NEWTON") + ";");
    out.line("++mem->newton_recovered;");
  }
  out.line("return " + ctx_.macro(worst ? "STATUS_OK" : "STATUS_NEWTON") + ";");
  out.close();
  out.line("");
}

void NewtonConvergence::emit_declarations(CodeWriter& out) const {
  if (checked())
    out.line(ctx_.pr.real() + " newton_previous, newton_last;  /* the step's last two squared Newton corrections */");
  if (refactorises_after_recovery()) out.line("int recovered = 0;  /* whether the last step needed a recovery */");
}

void NewtonConvergence::emit_reset(CodeWriter& out) const {
  out.line("mem->newton_iterations = 0;");
  out.line("mem->newton_recovered = 0;");
  out.line("mem->newton_theta2_max = " + ctx_.lit(0) + ";");
}

void NewtonConvergence::emit_first_step_count(CodeWriter& out) const {
  if (ctx_.options.newton_init > 0 && !solves_stages_in_sequence(ctx_))
    out.line("mem->newton_iterations += " + std::to_string(ctx_.options.newton_init) + ";");
}

void NewtonConvergence::emit_iterations(CodeWriter& out) const {
  if (refactorises_after_recovery()) {
    out.comment("After a step that needed a recovery, its M, from its converged stages, is likely too far from "
                "this step's for the modified Newton iterations to contract (Hairer and Wanner IV.8: a new Jacobian "
                "after slow convergence): M is then factorised at this step's initial guess, as the other schemes do "
                "every step.");
    out.open("if (recovered)");
    out.line("recovered = 0;");
    system_.matrix_call(out, "t", false);
    out.close();
  }
  if (solves_stages_in_sequence(ctx_)) {
    for (int i = 0; i < ctx_.stages(); ++i) emit_stage_iterations(i, out);
    return;
  }
  // Without extra first-step iterations, the first step's first one starts from K = 0.
  emit_tested_iterations(system_.iteration_call("t", ctx_.options.newton_init == 0 ? "step == 0" : "0"),
                         system_.later_iteration_call("t"), "", out);
}

void NewtonConvergence::emit_tested_iterations(const std::string& first, const std::string& later,
                                               const std::string& stage_argument, CodeWriter& out) const {
  const int n = ctx_.options.newton;
  for (int i = 0; i < n; ++i) {
    const std::string call = (i == 0 ? first : later) + ";";
    out.line(!checked() ? call : i == n - 2 ? "newton_previous = " + call : i == n - 1 ? "newton_last = " + call
                                                                                  : "(void)" + call);
  }
  out.line("mem->newton_iterations += " + std::to_string(n) + ";");
  emit_test(stage_argument, out);
}

void NewtonConvergence::emit_stage_iterations(int i, CodeWriter& out) const {
  const int extra = ctx_.options.newton_init, ny = ctx_.ny();
  const std::string stage = std::to_string(i);
  const std::string unchecked =
      std::string(checked() ? "(void)" : "") + system_.stage_iteration_call("t", stage) + ";";
  if (explicit_stage(ctx_, i)) {
    out.line(unchecked + "  /* explicit stage " + stage + " */");
    return;
  }
  // After the first step a later stage starts from the line through the
  // step's last two converged stages of distinct nodes, at c_i: nearer than
  // the previous stage's unknowns on a smooth solution (an O(h^2) guess, not
  // O(h), so the iterations that pass the test leave less error: the
  // pendulum's at 13 steps 2e-7 instead of 9e-6), and not spoilt by a fast
  // transient as the extrapolation from the last step is (Robertson's step
  // after the initial layer diverges from it; a parabola through three
  // stages, with weights up to 6, diverges there too). The first step's
  // guess stays k_i = 0 after the converged earlier stages (a linearly
  // implicit predictor): on Robertson's kinetics the previous stage's
  // unknowns lead it into a spurious root of the stage equations.
  const methods::Tableau& tableau = ctx_.tableau;
  std::vector<int> from;
  for (int j = i - 1; j >= 0 && from.size() < 2; --j)
    if (std::none_of(from.begin(), from.end(), [&](int m) { return tableau.c(m) == tableau.c(j); })) from.push_back(j);
  std::string guesses;
  if (!from.empty())
    guesses = from.size() == 1 ? " After the first step the stage starts from the previous stage's converged unknowns."
                               : " After the first step the stage starts from the line through the last two converged "
                                 "stages at c_i.";
  if (extra > 0)
    guesses += " The call's first step makes " + std::to_string(extra) +
               " extra iteration(s) first, each with the stage's blocks of M factorised at the current iterate.";
  out.comment("Stage " + stage + ": its Newton iterations" +
              (checked() ? ", the convergence test and the recovery." : ".") + guesses);
  if (!from.empty()) {
    methods::Vector nodes(static_cast<Eigen::Index>(from.size()));
    for (std::size_t m = 0; m < from.size(); ++m) nodes(static_cast<Eigen::Index>(m)) = tableau.c(from[m]);
    out.open("if (step > 0)");
    for (int q = 0; q < ny; ++q) {
      LinearCombination v(ctx_);
      for (std::size_t m = 0; m < from.size(); ++m)
        v.add(methods::lagrange(nodes, static_cast<int>(m), tableau.c(i)), element("mem->k", from[m] * ny + q));
      out.line(element("mem->k", i * ny + q) + " = " + v.str() + ";");
    }
    out.close();
  }
  if (extra > 0) {
    out.open(from.empty() ? "if (step == 0)" : "else");
    for (int e = 0; e < extra; ++e) {
      system_.stage_matrix_call(out, "t", stage);
      out.line(unchecked);
    }
    out.line("mem->newton_iterations += " + std::to_string(extra) + ";");
    out.close();
  }
  const std::string call = system_.stage_iteration_call("t", stage);
  emit_tested_iterations(call, call, ", " + stage, out);
}

void NewtonConvergence::emit_test(const std::string& stage_argument, CodeWriter& out) const {
  if (!checked()) return;
  const std::string converged = ctx_.name("newton_converged") + "(mem, newton_previous, newton_last)";
  if (!recovers()) {
    out.line("if (!" + converged + ") return " + ctx_.macro("STATUS_NEWTON") + ";");
    return;
  }
  const bool worst = ctx_.options.worst_path;
  if (worst) {
    out.comment("--worst-path: every step recovers, whether or not its iterations converged.");
    out.line("(void)" + converged + ";");
  } else {
    out.open("if (!" + converged + ")");
  }
  if (refactorises_after_recovery()) out.line("recovered = 1;");
  out.line("status = " + ctx_.name("newton_recover") + "(mem, t, u, p, newton_last" + stage_argument + ");");
  out.line("if (status != " + ctx_.macro("STATUS_OK") + ") return status;");
  if (!worst) out.close();
}

}  // namespace irkgen::codegen
