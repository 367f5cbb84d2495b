#include "codegen/explicit/erk_step.h"

namespace irkgen::codegen {

std::vector<MemoryMember> erk_memory(const EmitContext& ctx) {
  const int nx = ctx.nx(), nw = ctx.nw();
  std::vector<MemoryMember> memory = {
      {"real", "x", nx, "state x_n at the start of the current step"},
      {"real", "k", ctx.nk(), "stage derivatives k_i = f(t_n + c_i h, X_i): k[i*NX + r]"},
  };
  if (ctx.sensitivities()) {
    memory.push_back(sensitivity_member(ctx));
    if (!ctx.fns.jac.empty()) memory.push_back({"real", "dk", ctx.nk() * nw, "dk_i/dw, row-major: dk[(i*NX + r)*NW + w]"});
  }
  return memory;
}

StepCode emit_erk(const EmitContext& ctx) {
  const int nx = ctx.nx(), s = ctx.stages(), nw = ctx.nw();
  const bool sens = ctx.sensitivities() && !ctx.fns.jac.empty();
  const bool computed_jac = sens && ctx.varying() > 0;
  const std::string r = ctx.pr.real();
  StepCode code;
  code.memory = erk_memory(ctx);

  CodeWriter& out = code.functions;
  out.comment(std::string("One explicit Runge-Kutta step (thesis eq. 2.4)") +
              (sens ? " with its variational equations: dX_i = dx_n + h sum_j a_ij dk_j, dk_i = df/dx(X_i) dX_i "
                      "+ df/d(u,p)(X_i)."
                    : "."));
  out.line("static int " + ctx.name("erk_step") + "(" + ctx.name("memory") + "* mem, " + r + " t, const " + r +
           "* u, const " + r + "* p)");
  out.open("");
  out.line(r + " X[" + std::to_string(nx) + "];");
  if (sens) {
    if (computed_jac) out.line(r + " jac[" + std::to_string(ctx.varying()) + "];");
    out.line(r + " dX[" + std::to_string(nx * nw) + "];");
    out.line(r + "* const dk = mem->dk;");
    out.line(r + "* const sens = mem->sens;");
  }
  out.line(r + "* const x = mem->x;");
  out.line(r + "* const k = mem->k;");
  auto dk_at = [&](int stage, int row, int w) { return element("dk", (stage * nx + row) * nw + w); };
  for (int i = 0; i < s; ++i) {
    emit_stage_state(ctx, i, "x", "k", out);
    const std::string k_i = "k + " + std::to_string(i * nx);
    if (computed_jac)
      profiled(ctx, Phase::Jacobian, out,
               [&] { out.line(ctx.name("ode_jac") + "(" + stage_time(ctx, i) + ", X, u, p, " + k_i + ", jac);"); });
    else
      emit_values_at(ctx.model, ctx.fns, ctx.pr, {stage_time(ctx, i), "t", "X", "", 0}, "k", i * nx, out);
    if (!sens) continue;
    for (int c = 0; c < nx; ++c)
      for (int w = 0; w < nw; ++w) {
        if (!ctx.fns.sens[c][w]) continue;
        LinearCombination v(ctx);
        v.add(element("sens", c * nw + w));
        for (int j = 0; j < i; ++j) v.add(ctx.h * ctx.tableau.a(i, j), dk_at(j, c, w));
        out.line(element("dX", c * nw + w) + " = " + v.str() + ";");
      }
    for (int row = 0; row < nx; ++row)
      for (int w = 0; w < nw; ++w) {
        if (!ctx.fns.sens[row][w]) continue;
        LinearCombination v(ctx);
        for (int c = 0; c < nx; ++c)
          if (ctx.fns.sens[c][w]) v.add_jacobian(1, 0, row, c, element("dX", c * nw + w));
        if (w >= nx) v.add_jacobian(1, 0, row, w);
        out.line(dk_at(i, row, w) + " = " + v.str() + ";");
      }
  }
  emit_state_update(ctx, "x", "k", out);
  if (sens)
    for (int row = 0; row < nx; ++row)
      for (int w = 0; w < nw; ++w) {
        if (!ctx.fns.sens[row][w]) continue;
        LinearCombination v(ctx);
        v.add(element("sens", row * nw + w));
        for (int i = 0; i < s; ++i) v.add(ctx.h * ctx.tableau.b(i), dk_at(i, row, w));
        out.line(element("sens", row * nw + w) + " = " + v.str() + ";");
      }
  emit_finite_check(ctx, "x", nx, out);
  out.line("return " + ctx.macro("STATUS_OK") + ";");
  out.close();
  out.line("");

  code.advance.line("status = " + ctx.name("erk_step") + "(mem, t, u, p);");
  code.advance.line("if (status != " + ctx.macro("STATUS_OK") + ") return status;");
  return code;
}

}  // namespace irkgen::codegen
