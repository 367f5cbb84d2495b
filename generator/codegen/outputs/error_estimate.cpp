#include "codegen/outputs/error_estimate.h"

#include <cmath>
#include <string>

namespace irkgen::codegen {

int companion_steps(int steps) { return 2 * steps; }

Options companion_options(const Options& main) {
  Options o = main;
  o.prefix = main.prefix + "companion_";
  o.steps = companion_steps(main.steps);
  o.sens = Sensitivities::None;
  o.hessian = false;
  o.outputs.clear();
  o.error_estimate = false;
  o.emit_driver = false;
  o.profile = false;
  o.embedded = true;
  return o;
}

namespace {

// |1 - (H/h)^p|, H/h = N / N_c.
long double extrapolation_divisor(const EmitContext& ctx) {
  const long double ratio = static_cast<long double>(ctx.options.steps) / companion_steps(ctx.options.steps);
  return std::fabs(1 - std::pow(ratio, static_cast<long double>(ctx.tableau.order)));
}

// err = max(err, |v - v_companion| / DIVISOR / (ATOL + RTOL |v|)).
void emit_scaled_max(const EmitContext& ctx, const std::string& v, const std::string& companion, CodeWriter& out) {
  const std::string abs = ctx.macro("PIVOT_ABS");
  out.line("ratio = " + abs + "(" + v + " - " + companion + ") / (" + ctx.macro("RICHARDSON_DIVISOR") + " * (" +
           ctx.macro("ATOL") + " + " + ctx.macro("RTOL") + " * " + abs + "(" + v + ")));");
  out.line("if (ratio > mem->error_estimate) mem->error_estimate = ratio;");
}

}  // namespace

void add_error_estimate_memory(const EmitContext& ctx, std::vector<MemoryMember>& memory) {
  if (!ctx.options.error_estimate) return;
  const std::string over_z = ctx.nz() > 0 && !ctx.estimates_by_embedded_pair() ? " (and so over z)" : "";
  memory.push_back({"real", "error_estimate", 1,
                    "the last call's estimated error at T, max_r |x_r - x(T)_r| / (ATOL + RTOL |x_r|)" + over_z +
                        (ctx.estimates_by_embedded_pair()
                             ? std::string(" by the sum of the embedded pair's local estimates (error_sum)")
                             : std::string(" by Richardson extrapolation against the companion integrator; 1e30 "
                                           "when the companion failed")) +
                        "; above 1 the call returns STATUS_INACCURATE",
                    true});
  if (ctx.estimates_by_embedded_pair()) {
    memory.push_back({"real", "error_sum", ctx.nx(),
                      "per state, the sum over the call's steps of |(I - h gamma df/dx)^-1 h sum_j (b_j - b^_j) "
                      "k_j|, the embedded order-" + std::to_string(ctx.tableau.embedded_order) +
                          " method's local error estimate filtered by the last stage's factorisation"});
    return;
  }
  memory.push_back({ctx.name("companion_memory"), kCompanionMember, 1,
                    "the companion integrator's memory (" + std::to_string(companion_steps(ctx.options.steps)) +
                        " steps)",
                    true});
}

void emit_error_estimate_macros(const EmitContext& ctx, CodeWriter& out) {
  if (!ctx.options.error_estimate) return;
  out.line("#define " + ctx.macro("STATUS_INACCURATE") +
           " 6  /* the error estimate (mem->error_estimate) exceeded 1: every output is written, but less "
           "accurate than ATOL and RTOL ask (use more --steps) */");
  out.line("");
  if (ctx.estimates_by_embedded_pair())
    out.comment("The error estimate (--error-estimate): the sum over the steps of the embedded order-" +
                std::to_string(ctx.tableau.embedded_order) + " method's local error estimate |(I - h gamma df/dx)^-1 "
                "h sum_j (b_j - b^_j) k_j| per state, in units of ATOL + RTOL |x_r| (--atol, --rtol).");
  else
    out.comment("The error estimate (--error-estimate): |x_r - x_companion_r| / RICHARDSON_DIVISOR, with "
                "x_companion the companion's " + std::to_string(companion_steps(ctx.options.steps)) +
                " steps, in units of ATOL + RTOL |x_r| (--atol, --rtol). RICHARDSON_DIVISOR = |1 - (STEPS / " +
                std::to_string(companion_steps(ctx.options.steps)) + ")^" + std::to_string(ctx.tableau.order) +
                "|, the method's order " + std::to_string(ctx.tableau.order) + ".");
  out.line("#define " + ctx.macro("ATOL") + " " + ctx.lit(ctx.options.atol));
  out.line("#define " + ctx.macro("RTOL") + " " + ctx.lit(ctx.options.rtol));
  if (!ctx.estimates_by_embedded_pair())
    out.line("#define " + ctx.macro("RICHARDSON_DIVISOR") + " " + ctx.lit(extrapolation_divisor(ctx)));
}

void emit_error_estimate_declarations(const EmitContext& ctx, CodeWriter& out) {
  if (!ctx.options.error_estimate) return;
  const std::string r = ctx.pr.real();
  if (!ctx.estimates_by_embedded_pair()) {
    out.line(r + " x_companion[" + std::to_string(ctx.nx()) + "];  /* the companion's x(T) */");
    if (ctx.nz() > 0) out.line(r + " z_companion[" + std::to_string(ctx.nz()) + "];");
  }
  out.line(r + " ratio;");
  if (!ctx.estimates_by_embedded_pair()) out.line("int companion_status;");
}

void emit_error_estimate_reset(const EmitContext& ctx, CodeWriter& out) {
  if (!ctx.options.error_estimate) return;
  out.line("mem->error_estimate = " + ctx.lit(0) + ";");
  if (ctx.estimates_by_embedded_pair())
    for (int i = 0; i < ctx.nx(); ++i) out.line(element("mem->error_sum", i) + " = " + ctx.lit(0) + ";");
}

void emit_error_estimate_start(const EmitContext& ctx, CodeWriter& out) {
  if (!ctx.options.error_estimate || ctx.estimates_by_embedded_pair()) return;
  const bool dae = ctx.nz() > 0;
  out.comment("The error estimate's companion: the same integration in " +
              std::to_string(companion_steps(ctx.options.steps)) + " steps, without sensitivities.");
  out.line("companion_status = " + ctx.name("companion_integrate") + "(&mem->companion, t0, x0, " + (dae ? "z0, " : "") +
           "u, p, x_companion, 0" + (dae ? ", z_companion, 0" : "") + ");");
}

void emit_error_estimate_step(const EmitContext& ctx, CodeWriter& out) {
  if (!ctx.estimates_by_embedded_pair()) return;
  const methods::Tableau& t = ctx.tableau;
  const int last = (t.stages() - 1) * ctx.ny();
  out.comment("The embedded pair's local error estimate, filtered by the last stage's I - h gamma df/dx (Hairer and "
              "Wanner II, IV.8: the raw difference overestimates stiff components by their h |lambda|): the "
              "solve with the last stage's blocks of M (generator/codegen/outputs/error_estimate.h).");
  out.open("");
  // (The solve reads the last stage's entries only: its z rows are zero.)
  out.line(ctx.pr.real() + " e[" + std::to_string(ctx.nk()) + "];");
  for (int c = 0; c < ctx.nz(); ++c) out.line(element("e", last + ctx.nx() + c) + " = " + ctx.lit(0) + ";");
  for (int r = 0; r < ctx.nx(); ++r) {
    LinearCombination v(ctx);
    for (int j = 0; j < t.stages(); ++j) v.add(ctx.h * (t.b(j) - t.embedded(j)), element("mem->k", j * ctx.ny() + r));
    out.line(element("e", last + r) + " = " + v.str() + ";");
  }
  out.line(ctx.name("last_stage_solve") + "(mem, e);");
  for (int r = 0; r < ctx.nx(); ++r)
    out.line(element("mem->error_sum", r) + " += " + ctx.macro("PIVOT_ABS") + "(" + element("e", last + r) + ");");
  out.close();
}

void emit_error_estimate_finish(const EmitContext& ctx, CodeWriter& out) {
  if (!ctx.options.error_estimate) return;
  const std::string abs = ctx.macro("PIVOT_ABS");
  if (ctx.estimates_by_embedded_pair()) {
    out.comment("The summed local estimates in units of ATOL + RTOL |x_r|.");
    for (int i = 0; i < ctx.nx(); ++i) {
      out.line("ratio = " + element("mem->error_sum", i) + " / (" + ctx.macro("ATOL") + " + " + ctx.macro("RTOL") +
               " * " + abs + "(" + element("mem->x", i) + "));");
      out.line("if (ratio > mem->error_estimate) mem->error_estimate = ratio;");
    }
    return;
  }
  out.comment("Richardson's estimate of the error at T (generator/codegen/outputs/error_estimate.h).");
  out.open("if (companion_status != " + ctx.macro("STATUS_OK") + ")");
  out.line("mem->error_estimate = " + ctx.lit(1e30L) + ";");
  out.close();
  out.open("else");
  for (int i = 0; i < ctx.nx(); ++i) emit_scaled_max(ctx, element("mem->x", i), element("x_companion", i), out);
  for (int i = 0; i < ctx.nz(); ++i) emit_scaled_max(ctx, element("mem->z", i), element("z_companion", i), out);
  out.close();
}

std::string final_status(const EmitContext& ctx) {
  if (!ctx.options.error_estimate) return ctx.macro("STATUS_OK");
  return "mem->error_estimate > " + ctx.lit(1) + " ? " + ctx.macro("STATUS_INACCURATE") + " : " +
         ctx.macro("STATUS_OK");
}

}  // namespace irkgen::codegen
