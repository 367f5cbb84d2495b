#include "codegen/adjoint/adjoint_sweep.h"

#include <algorithm>
#include <string>

#include "codegen/adjoint/transposed_solve.h"

namespace irkgen::codegen {
namespace {

// An array the forward pass keeps per step for the sweep: mem->adjoint_<name>
// holds step n's copy of mem-><from> at n * size.
struct Kept {
  std::string type, name, from;
  int size;
  std::string doc;
};

std::vector<Kept> kept_arrays(const EmitContext& ctx, const NewtonStructure* newton) {
  if (!newton)
    return {{"real", "x", "x", ctx.nx(), "x_n of every step: adjoint_x[n*NX + r]"},
            {"real", "k", "k", ctx.nk(), "the stages k_i of every step: adjoint_k[n*NK + i*NX + r]"}};
  std::vector<Kept> kept;
  const bool qr = ctx.options.linear_solver == LinearSolver::Qr;
  if (newton->lu_size > 0)
    kept.push_back({"real", "lu", "lu", newton->lu_size,
                    std::string("every step's ") + (qr ? "QR" : "LU") +
                        " factors of M's run-time blocks at its converged stages (mem->lu)"});
  if (newton->rows > 0 && !qr)
    kept.push_back({"int", "perm", "lu_perm", newton->rows, "their row permutations (mem->lu_perm)"});
  if (newton->rows > 0)
    kept.push_back({"real", "dinv", "lu_dinv", newton->rows,
                    std::string("their reciprocals of ") + (qr ? "R" : "U") + "'s diagonal (mem->lu_dinv)"});
  if (ctx.varying() > 0)
    kept.push_back({"real", "jac", "jac", ctx.stages() * ctx.varying(),
                    "every step's stage Jacobians at its converged stages (mem->jac)"});
  return kept;
}

std::string memory_type(const EmitContext& ctx) { return ctx.name("memory"); }

// A DAE whose z(T) is the last stage's Z_s (stiffly accurate): its seed
// enters the last step's right-hand side; otherwise P_alg_adjoint takes it
// through the end-point correction.
bool seeds_last_stage(const EmitContext& ctx) { return ctx.nz() > 0 && ctx.tableau.stiffly_accurate(); }

void explicit_step(const EmitContext& ctx, const HessianCode* hessian, CodeWriter& out) {
  const int nx = ctx.nx(), nw = ctx.nw(), s = ctx.stages(), v = ctx.varying();
  const std::string r = ctx.pr.real();
  out.comment("Discrete adjoint of one explicit step (thesis eq. 2.4) from its kept x_n and k_i, stages in reverse: "
              "kbar_i = h b_i lambda + sum_{j>i} h a_ji sigma_j, sigma_i = df/dx(X_i)^T kbar_i, adj_(u,p) += "
              "df/d(u,p)(X_i)^T kbar_i; then lambda += sum_i sigma_i. adj holds (lambda, adj_(u,p)).");
  out.line("static void " + ctx.name("adjoint_step") + "(" + r + " t, const " + r + "* u, const " + r + "* p, const " +
           r + "* x, const " + r + "* k, " + (hessian ? hessian->step_parameters() : "") + r + "* adj)");
  out.open("");
  // With --hessian the forward pass has sensitivities, whose P_ode_jac
  // writes f too (emit_model_functions' jac_with_f), unless it is in place.
  const bool jacobian_with_values = ctx.sensitivities() && !jacobian_in_place(ctx.model.graph, ctx.fns);
  if (v > 0) {
    out.line(r + " X[" + std::to_string(nx) + "];");
    out.line(r + " jac[" + std::to_string(v) + "];");
    if (jacobian_with_values) out.line(r + " f[" + std::to_string(nx) + "];  /* unread */");
  }
  // kbar_q is read only through row q's entries of df/d(x, u, p).
  std::vector<bool> row_read(static_cast<std::size_t>(nx), false);
  for (const ModelFunctions::Entry& e : ctx.fns.jac)
    if (e.col < nw) row_read[static_cast<std::size_t>(e.row)] = true;
  const bool any_read = std::find(row_read.begin(), row_read.end(), true) != row_read.end();
  if (any_read) out.line(r + " kbar[" + std::to_string(nx) + "];");
  out.line(r + " sigma[" + std::to_string(s * nx) + "];");
  bool reads_stages = false;  // X_i reads k_j (not for one stage)
  for (int i = 0; i < s; ++i)
    for (int j = 0; j < i; ++j) reads_stages = reads_stages || ctx.tableau.a(i, j) != 0;
  if (v == 0)
    out.line("(void)t; (void)u; (void)p; (void)x; (void)k;");
  else if (!reads_stages)
    out.line("(void)k;");
  for (int i = s - 1; i >= 0; --i) {
    for (int q = 0; q < nx; ++q) {
      if (!row_read[static_cast<std::size_t>(q)]) continue;
      LinearCombination kbar(ctx);
      kbar.add(ctx.h * ctx.tableau.b(i), element("adj", q));
      for (int j = i + 1; j < s; ++j) kbar.add(ctx.h * ctx.tableau.a(j, i), element("sigma", j * nx + q));
      out.line(element("kbar", q) + " = " + kbar.str() + ";");
    }
    if (v > 0) {
      emit_stage_state(ctx, i, "x", "k", out);
      profiled(ctx, Phase::Jacobian, out, [&] {
        if (jacobian_with_values)  // the forward sensitivities' P_ode_jac(..., f, jac)
          out.line(jacobian_function(ctx.fns, ctx.pr) + "(" + stage_time(ctx, i) + ", X, u, p, f, jac);");
        else
          emit_jacobian_at(ctx.model, ctx.fns, ctx.pr, {stage_time(ctx, i), "t", "X", "k", i * ctx.ny()}, "jac", 0,
                           out);
      });
    }
    for (int c = 0; c < nw; ++c) {
      LinearCombination sum(ctx);
      if (c >= nx) sum.add(element("adj", c));
      for (int q = 0; q < nx; ++q) sum.add_jacobian(1, 0, q, c, element("kbar", q));
      out.line((c < nx ? element("sigma", i * nx + c) : element("adj", c)) + " = " + sum.str() + ";");
    }
    if (hessian) {
      out.comment("--hessian: stage " + std::to_string(i) + "'s term V_i^T (sum_q kbar_q d^2 f_q) V_i.");
      hessian->emit_stage(i, [](int row) { return element("kbar", row); }, out);
    }
  }
  for (int c = 0; c < nx; ++c) {
    LinearCombination sum(ctx);
    sum.add(element("adj", c));
    for (int i = 0; i < s; ++i) sum.add(element("sigma", i * nx + c));
    out.line(element("adj", c) + " = " + sum.str() + ";");
  }
  out.close();
  out.line("");
}

void implicit_step(const EmitContext& ctx, const NewtonStructure& newton, bool outputs, const HessianCode* hessian,
                   CodeWriter& out) {
  const int nx = ctx.nx(), nw = ctx.nw(), ny = ctx.ny(), nk = ctx.nk(), s = ctx.stages(), v = ctx.varying();
  const std::string r = ctx.pr.real();
  CodeWriter solve;
  const TransposedSolveUses uses = emit_transposed_solve(ctx, newton, solve);
  CodeWriter update;  // lambda -= (dF/dx_n)^T mu, adj_(u,p) -= (dF/d(u,p))^T mu
  bool update_reads_jac = false;
  for (int c = 0; c < nw; ++c) {
    LinearCombination sum(ctx);
    sum.add(element("adj", c));
    bool depends_on_c = false;  // no row reads w_c: adj_c stays
    for (int i = 0; i < s; ++i)
      for (int q = 0; q < ny; ++q) {
        const ModelFunctions::Entry* e = ctx.fns.entry(q, c);
        if (!e) continue;
        depends_on_c = true;
        update_reads_jac = update_reads_jac || !e->constant;
        sum.add_jacobian(-ctx.fns.sign(q), i * v, q, c, element("b", i * ny + q));
      }
    if (depends_on_c) update.line(element("adj", c) + " = " + sum.str() + ";");
  }
  // The kept arrays of one step, as parameters: lu, perm and dinv (the
  // factors), jac (the stage Jacobians).
  std::string params, unused;
  for (const Kept& k : kept_arrays(ctx, &newton)) {
    const bool read = k.name == "lu" ? uses.lu : k.name == "jac" ? uses.jac || update_reads_jac : uses.factors;
    params += "const " + (k.type == "real" ? r : k.type) + "* " + k.name + ", ";
    if (!read) unused += "(void)" + k.name + "; ";
  }
  out.comment("Discrete adjoint of one implicit step (thesis 3.4) from the factors of M = dF/dK and the stage "
              "Jacobians its forward pass kept at its converged stages: M^T mu = h (b (x) lambda) in b" +
              std::string(seeds_last_stage(ctx) ? ", plus the seed of z_{n+1} = Z_s in the last stage's z rows (seed_z: "
                                         "lambda_z for the call's last step, 0 before)"
                                       : "") +
              ", then lambda -= (dF/dx_n)^T mu and adj_(u,p) -= (dF/d(u,p))^T mu. adj holds (lambda, adj_(u,p)).");
  const int nz = seeds_last_stage(ctx) ? ctx.nz() : 0;
  if (nz > 0) params += "const " + r + "* seed_z, ";
  if (outputs) params += "const " + r + "* extra, ";
  if (hessian) params += hessian->step_parameters();
  out.line("static void " + ctx.name("adjoint_step") + "(" + params + r + "* adj)");
  out.open("");
  bool depends = false;  // whether F depends on (x_n, u, p) at all
  for (const ModelFunctions::Entry& e : ctx.fns.jac) depends = depends || e.col < nw;
  if (!depends) {
    out.line(unused + (nz > 0 ? "(void)seed_z; " : "") + (outputs ? "(void)extra; " : "") +
             (hessian ? hessian->unused_parameters() : "") + "(void)adj;  /* F does not depend on (x_n, u, p): lambda stays */");
    out.close();
    out.line("");
    return;
  }
  out.line(r + " b[" + std::to_string(nk) + "];");
  if (!unused.empty()) out.line(unused.substr(0, unused.size() - 1));
  for (int j = 0; j < s; ++j)
    for (int c = 0; c < ny; ++c) {
      LinearCombination rhs(ctx);
      if (c < nx) rhs.add(ctx.h * ctx.tableau.b(j), element("adj", c));
      if (c >= nx && j == s - 1 && nz > 0) rhs.add(element("seed_z", c - nx));  // z_{n+1} = Z_s
      if (outputs) rhs.add(element("extra", j * ny + c));
      out.line(element("b", j * ny + c) + " = " + rhs.str() + ";");
    }
  profiled(ctx, Phase::Solve, out, [&] { out.block(solve.str()); });
  out.block(update.str());
  if (hessian) hessian->emit_step("b", out);
  out.close();
  out.line("");
}

void sweep(const EmitContext& ctx, const NewtonStructure* newton, const ContinuousOutput& outputs,
           const HessianCode* hessian, CodeWriter& out) {
  const std::string r = ctx.pr.real();
  const std::string nx = ctx.macro("NX"), nw = ctx.macro("NW");
  out.comment(std::string("The backward sweep of --sens adjoint: from adj = (mem->lambda, 0), the steps' adjoints "
                          "in reverse order leave mem->adj = lambda^T d") +
              (ctx.nz() > 0 ? "(x(T), z(T))" : "x(T)") +
              "/d(x0, u, p)" +
                  (hessian ? std::string(" and mem->hess its derivative, the steps' terms added to hess = ") +
                                 (outputs.hessian_terms() ? "mem->hessian_outputs" : "0")
                           : std::string()) +
              ". Returns STATUS_NONFINITE, mem->adj" + (hessian ? " and mem->hess" : "") +
              " unchanged, if that is not finite.");
  out.line("static int " + ctx.name("adjoint") + "(" + memory_type(ctx) + "* mem, " + r + " t0, const " + r +
           "* u, const " + r + "* p)");
  out.open("");
  out.line(r + " adj[" + std::to_string(ctx.nw()) + "];");
  const int packed = ctx.hessian_size();
  if (hessian) out.line(r + " hess[" + std::to_string(packed) + "];");
  if (seeds_last_stage(ctx))
    out.line(r + " seed_z[" + std::to_string(ctx.nz()) + "];  /* of z(T) = the last step's Z_s */");
  else if (ctx.nz() > 0 && hessian)
    out.line(r + " nu[" + std::to_string(ctx.nz()) + "];  /* N^T nu = lambda_z at z(T)'s end-point correction */");
  if (!outputs.empty()) {
    out.line(r + " xbar[" + std::to_string(ctx.nx()) + "];  /* the step's output seeds' share of lambda_n */");
    out.line(r + " extra[" + std::to_string(ctx.nk()) + "];  /* ... of its stages' right-hand side */");
    outputs.emit_adjoint_declarations(out);
  }
  out.line("int step;");
  out.line("int i;");
  if (newton) out.line("(void)t0; (void)u; (void)p;");
  out.line("for (i = 0; i < " + nx + "; ++i) adj[i] = mem->lambda[i];");
  if (ctx.nw() > ctx.nx()) out.line("for (i = " + nx + "; i < " + nw + "; ++i) adj[i] = " + ctx.lit(0) + ";");
  if (hessian)
    out.line("for (i = 0; i < " + ctx.macro("HESS_SIZE") + "; ++i) hess[i] = " +
             (outputs.hessian_terms() ? std::string("mem->hessian_outputs[i]") : ctx.lit(0)) + ";");
  if (seeds_last_stage(ctx))
    out.line("for (i = 0; i < " + ctx.macro("NZ") + "; ++i) seed_z[i] = mem->lambda[" + nx + " + i];");
  else if (ctx.nz() > 0 && hessian) {  // z(T) from the end-point correction, and its second-order term
    out.line(ctx.name("alg_adjoint") + "(mem, adj, nu);");
    hessian->emit_end_point("nu", out);
  } else if (ctx.nz() > 0) {
    out.line(ctx.name("alg_adjoint") + "(mem, adj);");
  }
  out.open("for (step = " + ctx.macro("STEPS") + " - 1; step >= 0; --step)");
  std::string args;
  for (const Kept& k : kept_arrays(ctx, newton))
    args += "mem->adjoint_" + k.name + " + step * " + std::to_string(k.size) + ", ";
  if (!outputs.empty()) {
    out.line("for (i = 0; i < " + nx + "; ++i) xbar[i] = " + ctx.lit(0) + ";");
    out.line("for (i = 0; i < " + ctx.macro("NK") + "; ++i) extra[i] = " + ctx.lit(0) + ";");
    outputs.emit_adjoint_points(out);
  }
  if (newton) {
    out.line(ctx.name("adjoint_step") + "(" + args + (seeds_last_stage(ctx) ? "seed_z, " : "") +
             (outputs.empty() ? "" : "extra, ") + (hessian ? hessian->step_arguments() : "") + "adj);");
    if (!outputs.empty()) out.line("for (i = 0; i < " + nx + "; ++i) adj[i] += xbar[i];");
    if (seeds_last_stage(ctx))
      out.line("for (i = 0; i < " + ctx.macro("NZ") + "; ++i) seed_z[i] = " + ctx.lit(0) + ";");
  } else {
    out.line(ctx.name("adjoint_step") + "(t0 + (" + r + ")step * " + ctx.macro("STEP_SIZE") + ", u, p, " + args +
             (hessian ? hessian->step_arguments() : "") + "adj);");
  }
  out.close();
  emit_finite_check(ctx, "adj", ctx.nw(), out, false);
  if (hessian) emit_finite_check(ctx, "hess", packed, out, false);
  out.line("for (i = 0; i < " + nw + "; ++i) mem->adj[i] = adj[i];");
  if (hessian) out.line("for (i = 0; i < " + ctx.macro("HESS_SIZE") + "; ++i) mem->hess[i] = hess[i];");
  out.line("return " + ctx.macro("STATUS_OK") + ";");
  out.close();
  out.line("");
}

void keep(const Kept& k, CodeWriter& out) {
  out.line("{ int i; for (i = 0; i < " + std::to_string(k.size) + "; ++i) mem->adjoint_" + k.name + "[step * " +
           std::to_string(k.size) + " + i] = mem->" + k.from + "[i]; }");
}

}  // namespace

long adjoint_kept_values(const EmitContext& ctx, const NewtonStructure* newton, const HessianCode* hessian) {
  long per_step = 0;
  for (const Kept& k : kept_arrays(ctx, newton)) per_step += k.size;
  return per_step * ctx.options.steps + (hessian ? hessian->kept_values() : 0);
}

void add_adjoint_memory(const EmitContext& ctx, const NewtonStructure* newton, const ContinuousOutput& outputs,
                        const HessianCode* hessian, std::vector<MemoryMember>& memory) {
  if (!ctx.adjoint()) return;
  const bool dae = ctx.nz() > 0;
  memory.push_back({"real", "lambda", ctx.ny() + outputs.seeds(),
                    std::string("--sens adjoint: the seed lambda of ") + (dae ? "(x(T), z(T))" : "x(T)") +
                        (outputs.empty() ? "" : ", then of each output group's points, group by group") +
                        ", set by the caller before a call"});
  memory.push_back({"real", "adj", ctx.nw(),
                    std::string("lambda^T d") + (dae ? "(x(T), z(T))" : "x(T)") +
                        "/dw, w = (x0, u, p), written by a call that returns STATUS_OK"});
  for (const Kept& k : kept_arrays(ctx, newton))
    memory.push_back({k.type, "adjoint_" + k.name, ctx.options.steps * k.size, k.doc + ", for the sweep"});
  if (hessian) hessian->add_memory(memory);
  outputs.add_adjoint_memory(memory);
}

void add_adjoint(const EmitContext& ctx, const NewtonStructure* newton, const ContinuousOutput& outputs,
                 const HessianCode* hessian, StepCode& step) {
  if (!ctx.adjoint()) return;
  add_adjoint_memory(ctx, newton, outputs, hessian, step.memory);
  outputs.emit_adjoint_functions(step.after_outputs);
  if (hessian) {
    hessian->add_forward(step);
    outputs.emit_hessian_start(step.before_loop);
  }
  if (newton)
    implicit_step(ctx, *newton, !outputs.empty(), hessian, step.after_outputs);
  else
    explicit_step(ctx, hessian, step.after_outputs);
  sweep(ctx, newton, outputs, hessian, step.after_outputs);
  const std::vector<Kept> kept = kept_arrays(ctx, newton);
  std::size_t first = 0;
  if (!newton) {  // x_n, before the step advances it
    CodeWriter solve;
    keep(kept[first++], solve);
    solve.block(step.solve.str());
    step.solve = solve;
  }
  for (std::size_t i = first; i < kept.size(); ++i) keep(kept[i], step.advance);
  step.after_loop.comment("The discrete adjoint (--sens adjoint): the sweep back over the kept steps.");
  step.after_loop.line("status = " + ctx.name("adjoint") + "(mem, t0, u, p);");
  step.after_loop.line("if (status != " + ctx.macro("STATUS_OK") + ") return status;");
}

}  // namespace irkgen::codegen
