#include "codegen/integrator/integrator_files.h"

#include <utility>

#include "codegen/collocation/newton_convergence.h"
#include "codegen/collocation/newton_system.h"
#include "codegen/integrator/version.h"
#include "codegen/outputs/error_estimate.h"
#include "codegen/print/function_split.h"
#include "codegen/print/straight_line.h"

namespace irkgen::codegen {
namespace {

std::string symbol_list(const std::vector<model::Symbol>& symbols) {
  std::string out;
  for (const auto& s : symbols) out += (out.empty() ? "" : " ") + s.name;
  return out.empty() ? "none" : out;
}

std::string integrate_signature(const EmitContext& ctx, const ContinuousOutput& outputs) {
  const std::string r = ctx.pr.real();
  const bool dae = ctx.nz() > 0;
  return "int " + ctx.name("integrate") + "(" + ctx.name("memory") + "* mem, " + r + " t0, const " + r + "* x0, " +
         (dae ? "const " + r + "* z0, " : "") + "const " + r + "* u, const " + r + "* p, " + r + "* x_end, " + r +
         "* dx_end" + (dae ? ", " + r + "* z_end, " + r + "* dz_end" : "") + outputs.parameters() + ")";
}

// The input arrays checked for finiteness, besides t0, before anything is
// computed: x0, and z0, u, p where the model has them, with their sizes.
std::vector<std::pair<std::string, int>> checked_inputs(const EmitContext& ctx, const ContinuousOutput& outputs) {
  std::vector<std::pair<std::string, int>> inputs = {{"x0", ctx.nx()}};
  if (ctx.nz() > 0) inputs.push_back({"z0", ctx.nz()});
  if (ctx.model.nu() > 0) inputs.push_back({"u", ctx.model.nu()});
  if (ctx.model.np() > 0) inputs.push_back({"p", ctx.model.np()});
  if (ctx.adjoint()) inputs.push_back({"mem->lambda", ctx.ny() + outputs.seeds()});
  return inputs;
}

std::string member_type(const EmitContext& ctx, const MemoryMember& m) {
  return m.type == "real" ? ctx.pr.real() : m.type;
}

void emit_integrate(const EmitContext& ctx, const StepCode& step, const ContinuousOutput& outputs,
                    const std::vector<OutputGroupPlan>& plans, CodeWriter& out) {
  const int nx = ctx.nx(), nz = ctx.nz(), nw = ctx.nw();
  const std::string r = ctx.pr.real();
  if (ctx.sensitivities()) {  // NX x NW assignments each: functions of their own, in parts when long
    std::vector<std::string> start, store;
    if (ctx.loops_over_directions()) {
      const auto loop = [](int count, const std::string& statement) {
        return "for (i = 0; i < " + std::to_string(count) + "; ++i) " + statement + "\n";
      };
      start.push_back("int i;\n" + loop(nx * nw, "mem->sens[i] = " + ctx.lit(0) + ";") +
                      loop(nx, "mem->sens[i * " + std::to_string(nw + 1) + "] = " + ctx.lit(1) + ";") +
                      (nz > 0 ? loop(nz * nw, "mem->sens_z[i] = " + ctx.lit(0) + ";") : ""));
      store.push_back("int i;\n" + loop(nx * nw, "dx_end[i] = mem->sens[i];") +
                      (nz > 0 ? loop(nz * nw, "dz_end[i] = mem->sens_z[i];") : ""));
    } else {
      // Only the entries in the pattern of dx/dw are read (and written) by the
      // steps; P_store_sensitivities prints the others' values of [I 0 0].
      for (int i = 0; i < nx; ++i)
        for (int w = 0; w < nw; ++w)
          if (ctx.fns.sens[i][w])
            start.push_back(element("mem->sens", i * nw + w) + " = " + ctx.lit(i == w ? 1 : 0) + ";\n");
      for (int i = 0; i < nz * nw; ++i) start.push_back(element("mem->sens_z", i) + " = " + ctx.lit(0) + ";\n");
      for (int i = 0; i < nx; ++i)
        for (int w = 0; w < nw; ++w)
          store.push_back(element("dx_end", i * nw + w) + " = " +
                          (ctx.fns.sens[i][w] ? element("mem->sens", i * nw + w) : ctx.lit(i == w ? 1 : 0)) + ";\n");
      for (int i = 0; i < nz * nw; ++i) store.push_back(element("dz_end", i) + " = " + element("mem->sens_z", i) + ";\n");
    }
    const int lines = ctx.options.max_function_lines;
    emit_statement_function(nz > 0 ? "dx_0/dw = [I 0 0]; dz/dw is written by every step." : "dx_0/dw = [I 0 0].",
                            ctx.name("start_sensitivities"), "(" + ctx.name("memory") + "* mem)", "(mem)", start,
                            lines, ctx.pr, out);
    emit_statement_function("dx_end = dx/dw" + std::string(nz > 0 ? ", dz_end = dz/dw." : "."),
                            ctx.name("store_sensitivities"),
                            "(const " + ctx.name("memory") + "* mem, " + r + "* dx_end" +
                                (nz > 0 ? ", " + r + "* dz_end)" : ")"),
                            nz > 0 ? "(mem, dx_end, dz_end)" : "(mem, dx_end)", store, lines, ctx.pr, out);
  }
  out.line("void " + ctx.name("init") + "(" + ctx.name("memory") + "* mem)");
  out.open("");
  for (int i = 0; i < ctx.nk(); ++i) out.line("mem->k[" + std::to_string(i) + "] = " + ctx.lit(0) + ";");
  out.close();
  out.line("");
  out.line(integrate_signature(ctx, outputs));
  out.open("");
  out.line("int status;");
  out.line("int step;");
  out.block(step.declarations.str());
  emit_error_estimate_declarations(ctx, out);
  outputs.emit_declarations(out);
  if (!ctx.sensitivities()) {
    std::string unused = nz > 0 ? "(void)dx_end; (void)dz_end;" : "(void)dx_end;";
    for (const OutputGroupPlan& g : plans) unused += " (void)dy_" + g.group->name + ";";
    out.line(unused);
  }
  out.block(step.call_start.str());
  emit_error_estimate_reset(ctx, out);
  std::vector<std::string> inputs = {"t0"};
  for (const auto& [name, size] : checked_inputs(ctx, outputs))
    for (int i = 0; i < size; ++i) inputs.push_back(element(name, i));
  out.comment("Nothing is computed from an infinite or NaN input.");
  emit_finite_check(ctx, inputs, "STATUS_BAD_INPUT", out);
  for (int i = 0; i < nx; ++i) out.line(element("mem->x", i) + " = " + element("x0", i) + ";");
  for (int i = 0; i < nz; ++i) out.line(element("mem->z", i) + " = " + element("z0", i) + ";");
  emit_error_estimate_start(ctx, out);
  if (ctx.sensitivities()) out.line(ctx.name("start_sensitivities") + "(mem);");
  out.block(step.before_loop.str());
  out.open("for (step = 0; step < " + ctx.macro("STEPS") + "; ++step)");
  out.line("const " + r + " t = t0 + (" + r + ")step * " + ctx.macro("STEP_SIZE") + ";");
  out.block(step.solve.str());
  outputs.emit_inside_step(out);
  out.block(step.advance.str());
  emit_error_estimate_step(ctx, out);
  outputs.emit_step_end(out);
  out.block(step.next.str());
  out.close();
  emit_error_estimate_finish(ctx, out);
  if (ctx.sensitivities() && ctx.loops_over_directions()) {
    emit_finite_check(ctx, "mem->sens", nx * nw, out);
  } else if (ctx.sensitivities()) {  // the entries in the pattern of dx/dw: the others keep [I 0 0]
    std::vector<std::string> varying;
    for (int i = 0; i < nx; ++i)
      for (int w = 0; w < nw; ++w)
        if (ctx.fns.sens[i][w]) varying.push_back(element("mem->sens", i * nw + w));
    if (!varying.empty()) emit_finite_check(ctx, varying, "STATUS_NONFINITE", out);
  }
  if (ctx.sensitivities() && nz > 0) emit_finite_check(ctx, "mem->sens_z", nz * nw, out);
  out.block(step.after_loop.str());
  for (int i = 0; i < nx; ++i) out.line(element("x_end", i) + " = " + element("mem->x", i) + ";");
  for (int i = 0; i < nz; ++i) out.line(element("z_end", i) + " = " + element("mem->z", i) + ";");
  if (ctx.sensitivities())
    out.line(ctx.name("store_sensitivities") + (nz > 0 ? "(mem, dx_end, dz_end);" : "(mem, dx_end);"));
  out.line("return " + final_status(ctx) + ";");
  out.close();
}

// The bounds on one call's worst path (issue 36; docs/TARGETS.md).
void emit_worst_case(const EmitContext& ctx, const Budget& budget, CodeWriter& out) {
  std::string path;
  if (ctx.tableau.is_explicit()) {
    path = "an explicit method's calls all take the same path";
  } else {
    path = ctx.newton_check() && ctx.options.newton_recover > 0
               ? (solves_stages_in_sequence(ctx)
                      ? "every stage with all NEWTON_RECOVER recoveries, its blocks of M refactorised in each"
                      : "every step with all NEWTON_RECOVER recoveries, M refactorised in each")
               : "every step's fixed iterations";
    if (ctx.nz() > 0) path += ", the consistency of z0 with all " + std::to_string(ctx.options.alg_init) + " iterations";
  }
  if (ctx.options.error_estimate && !ctx.estimates_by_embedded_pair())
    path += ", the error estimate's companion on its worst path too";
  out.line("");
  out.comment("The worst case of one call: " + path +
              " (--worst-path generates that path). Estimated before generation (docs/TARGETS.md, \"Worst case per "
              "call\"): floating-point operations, and cycles per Cortex-M core at the instruction timings of "
              "qemu/cycles.py, without wait states (soft float on a core without an FPU for this precision).");
  out.line("#define " + ctx.macro("WORST_FLOPS") + " " + std::to_string(budget.code.worst_flops_per_call) + "L");
  for (const Core& core : cores())
    out.line("#define " + ctx.macro(std::string("WORST_CYCLES_") + core.macro) + " " +
             std::to_string(worst_cycles(budget, core, ctx.pr.precision())) + "L");
}

}  // namespace

void emit_header(const EmitContext& ctx, const StepCode& step, const ContinuousOutput& outputs, const Budget& budget,
                 const std::string& guard, const std::string& companion, CodeWriter& out) {
  const model::Model& m = ctx.model;
  const std::string r = ctx.pr.real();
  const std::string mem = ctx.name("memory");
  out.comment(ctx.name("integrator.h") + ": fixed-step " + ctx.tableau.name + " integrator for model '" + m.name +
              "'. Generated by irkgen " + generator_version() + " from " + m.file_name() +
              "; do not edit. Options: " + ctx.options.describe());
  out.line("#ifndef " + guard);
  out.line("#define " + guard);
  out.line("");
  if (ctx.options.worst_path) {
    out.comment("Generated with --worst-path, for measuring the worst case only: every step of an implicit method "
                "takes all its Newton recoveries and a DAE all its consistency iterations, whatever their "
                "convergence.");
    out.line("");
  }
  if (!companion.empty()) {
    out.comment("The error estimate's companion integrator (--error-estimate, generator/codegen/outputs/error_estimate.h).");
    out.block(companion);
    out.line("");
  }
  out.line("#ifdef __cplusplus");
  out.line("extern \"C\" {");
  out.line("#endif");
  out.line("");
  out.comment("Sizes.");
  out.line("#define " + ctx.macro("NX") + " " + std::to_string(ctx.nx()) + "  /* states: " + symbol_list(m.states) + " */");
  out.line("#define " + ctx.macro("NZ") + " " + std::to_string(ctx.nz()) + "  /* algebraic states: " +
           symbol_list(m.algebraics) + " */");
  out.line("#define " + ctx.macro("NU") + " " + std::to_string(m.nu()) + "  /* controls: " + symbol_list(m.controls) + " */");
  out.line("#define " + ctx.macro("NP") + " " + std::to_string(m.np()) + "  /* parameters: " + symbol_list(m.parameters) + " */");
  out.line("#define " + ctx.macro("NW") + " " + std::to_string(ctx.nw()) + "  /* sensitivity directions w = (x0, u, p) */");
  out.line("#define " + ctx.macro("STAGES") + " " + std::to_string(ctx.stages()) + "  /* Runge-Kutta stages, method order " +
           std::to_string(ctx.tableau.order) + " */");
  if (!ctx.fns.ode_form)
    out.line("#define " + ctx.macro("NV") + " " + std::to_string(2 * ctx.nx() + ctx.nz() + m.nu() + m.np()) +
             "  /* residual Jacobian columns v = (xdot, x, z, u, p) */");
  out.line("#define " + ctx.macro("NK") + " " + std::to_string(ctx.nk()) + "  /* stage unknowns per step: STAGES*(NX+NZ) */");
  out.line("#define " + ctx.macro("STEPS") + " " + std::to_string(ctx.options.steps) + "  /* steps per call */");
  out.line("#define " + ctx.macro("HORIZON") + " " + ctx.lit(ctx.options.horizon) + "  /* time integrated per call */");
  out.line("#define " + ctx.macro("STEP_SIZE") + " " + ctx.lit(ctx.h) + "  /* HORIZON / STEPS */");
  out.line("#define " + ctx.macro("SENSITIVITIES") + " " + (ctx.sensitivities() ? "1" : "0") + "  /* --sens " +
           to_string(ctx.options.sens) + " */");
  if (ctx.adjoint())
    out.line("#define " + ctx.macro("ADJOINT") +
             " 1  /* --sens adjoint: mem->lambda seeds the backward sweep, mem->adj = lambda^T dx(T)/dw */");
  if (ctx.hessian()) {
    out.line("#define " + ctx.macro("HESSIAN") + " 1  /* --hessian: mem->hess = lambda^T d^2" +
             (ctx.nz() > 0 ? "(x(T), z(T)" : "(x(T)") + (outputs.empty() ? ")" : ", y)") + "/dw^2 */");
    out.line("#define " + ctx.macro("HESS_SIZE") + " " + std::to_string(ctx.hessian_size()) +
             "  /* NW*(NW+1)/2: its packed lower triangle, hess[i*(i+1)/2 + j] for j <= i */");
  }
  out.line("");
  if (ctx.options.profile) {
    out.comment("Profiling build (--profile): " + ctx.name("integrate") + " calls " + ctx.name("profile_enter") +
                "(phase) and " + ctx.name("profile_leave") +
                "(phase) around every LU factorisation, linear solve and Jacobian evaluation. Define both (e.g. "
                "accumulating a cycle counter per phase); the rest of a call is its total minus the phases. Phases "
                "do not nest.");
    for (Phase phase : {Phase::Factorization, Phase::Solve, Phase::Jacobian})
      out.line("#define " + ctx.macro(phase_macro(phase)) + " " + std::to_string(static_cast<int>(phase)));
    out.line("#define " + ctx.macro("PHASES") + " " + std::to_string(kPhases));
    out.line("void " + ctx.name("profile_enter") + "(int phase);");
    out.line("void " + ctx.name("profile_leave") + "(int phase);");
    out.line("");
  }
  outputs.emit_header(out);
  out.comment("Status codes returned by " + ctx.name("integrate") + ". On any nonzero status " +
              (ctx.options.error_estimate ? std::string("but STATUS_INACCURATE (which writes every output) ")
                                          : std::string()) +
              "the " +
              (outputs.empty() ? std::string("outputs are left unchanged.")
                               : std::string("end values are left unchanged; the output groups' arrays may hold the "
                                             "points before the failure.")));
  out.line("#define " + ctx.macro("STATUS_OK") + " 0");
  out.line("#define " + ctx.macro("STATUS_SINGULAR") + " 1  /* a Newton matrix had a zero pivot column, or a pivot that is NaN or whose reciprocal overflows */");
  out.line("#define " + ctx.macro("STATUS_NONFINITE") + " 2  /* the state became infinite or NaN */");
  if (ctx.nz() > 0)
    out.line("#define " + ctx.macro("STATUS_INCONSISTENT") + " 3  /* z0 could not be made consistent: the last of " +
             std::to_string(ctx.options.alg_init) + " Newton corrections was above CONSISTENCY_TOL */");
  const auto inputs = checked_inputs(ctx, outputs);
  std::string listed = "t0";
  for (std::size_t i = 0; i < inputs.size(); ++i) listed += (i + 1 == inputs.size() ? " or " : ", ") + inputs[i].first;
  out.line("#define " + ctx.macro("STATUS_BAD_INPUT") + " 4  /* " + listed +
           " held an infinite or NaN value: nothing was computed */");
  if (ctx.newton_check())
    out.line("#define " + ctx.macro("STATUS_NEWTON") +
             " 5  /* a step's Newton iterations did not converge (NEWTON_TOL), not even after NEWTON_RECOVER "
             "recoveries: use more --steps */");
  emit_error_estimate_macros(ctx, out);
  if (ctx.nz() > 0) {
    out.line("");
    out.comment("Consistency of z0: max_i |dz_i| / (1 + |z_i|) of the last Newton correction on g(t0, x0, z) = 0 "
                "must not exceed this (the square root of the real type's epsilon).");
    out.line("#define " + ctx.macro("CONSISTENCY_TOL") + " " +
             ctx.lit(ctx.sqrt_epsilon()));
    out.comment("A correction this small (100 epsilon) ends the consistency iterations early: Newton's next one "
                "would be rounding. A z0 consistent already (the previous call's z_end) costs one iteration.");
    out.line("#define " + ctx.macro("CONSISTENCY_CONVERGED") + " " + ctx.lit(100 * ctx.epsilon()));
  }
  emit_newton_macros(ctx, out);
  emit_worst_case(ctx, budget, out);
  if (ctx.options.sens == Sensitivities::Fd) {
    out.line("");
    out.comment("Perturbation of the finite-difference sensitivities (--sens fd, thesis eq. 3.8): the power of two "
                "nearest the square root of the real type's epsilon, so that dividing by it is exact.");
    out.line("#define " + ctx.macro("FD_EPS") + " " + ctx.lit(ctx.fd_perturbation()));
  }
  out.line("");
  out.line("typedef " + std::string(ctx.pr.c_type()) + " " + r + ";");
  out.line("");
  out.comment("Working memory of one integrator instance, owned by the caller (static or on the stack: " +
              std::string("no allocation happens). Several instances may coexist."));
  out.open("typedef struct " + mem + "_");
  for (const MemoryMember& mm : step.memory)
    out.line(member_type(ctx, mm) + " " + mm.name + (mm.scalar ? "" : "[" + std::to_string(mm.size) + "]") + ";  /* " +
             mm.doc + " */");
  out.close(" " + mem + ";");
  out.line("");
  out.comment("Puts the memory in a defined state. " + ctx.name("integrate") +
              " initialises everything it reads, so this is only needed for tools that flag reads of "
              "uninitialised memory.");
  out.line("void " + ctx.name("init") + "(" + mem + "* mem);");
  out.line("");
  std::string doc = "Integrates from t0 to t0 + HORIZON in STEPS steps of " + ctx.tableau.name +
                    ". Inputs: x0[NX] initial state, ";
  if (ctx.nz() > 0) doc += "z0[NZ] a guess of the algebraic states, made consistent with x0 first, ";
  doc += "u[NU] controls held constant, p[NP] parameters (u and p may be NULL when NU or NP is 0). Outputs: "
         "x_end[NX] = x(t0 + HORIZON)";
  if (ctx.sensitivities())
    doc += " and dx_end[NX*NW], row-major: dx_end[i*NW + j] = d x_end[i] / d w[j] with w = (x0, u, p)";
  else
    doc += std::string("; dx_end is not written (generated with --sens ") + to_string(ctx.options.sens) +
           ") and may be NULL";
  if (ctx.adjoint())
    doc += std::string("; with the seed mem->lambda[") + (ctx.nz() > 0 ? "NX + NZ" : "NX") +
           (outputs.empty() ? "" : " + the groups' POINTS*NY") + "] set before the call, mem->adj[NW] = lambda^T d" +
           (ctx.nz() > 0 ? "(x_end, z_end" : "(x_end") + (outputs.empty() ? "" : ", y_NAME...") +
           ")/dw (the discrete adjoint, by a backward sweep over the steps kept in mem)";
  if (ctx.hessian())
    doc += std::string("; and mem->hess[HESS_SIZE] = lambda^T d^2") + (ctx.nz() > 0 ? "(x_end, z_end" : "(x_end") +
           (outputs.empty() ? "" : ", y_NAME...") + ")/dw^2, the packed lower triangle (--hessian)";
  if (ctx.nz() > 0)
    doc += std::string("; z_end[NZ] = z(t0 + HORIZON), consistent with x_end") +
           (ctx.sensitivities() ? ", and dz_end[NZ*NW] laid out like dx_end" : ", dz_end as dx_end");
  doc += ". x0 may alias x_end" + std::string(ctx.nz() > 0 ? " and z0 z_end" : "") + "." + outputs.documentation() +
         " Returns a STATUS_ code.";
  out.comment(doc);
  out.line(integrate_signature(ctx, outputs) + ";");
  out.line("");
  declare_public_model_functions(ctx.fns, ctx.pr, out);
  outputs.declare_functions(out);
  out.line("#ifdef __cplusplus");
  out.line("}");
  out.line("#endif");
  out.line("");
  out.line("#endif");
}

void emit_source(const EmitContext& ctx, const StepCode& step, const ContinuousOutput& outputs,
                 const std::vector<OutputGroupPlan>& plans, const std::string& header_name,
                 const std::string& companion, CodeWriter& out) {
  const model::Model& m = ctx.model;
  if (!ctx.options.embedded) {
    out.comment(ctx.name("integrator.c") + ": generated by irkgen " + generator_version() + " from " + m.file_name() +
                "; do not edit. Options: " + ctx.options.describe());
    out.line("#include \"" + header_name + "\"");
  }
  if (!companion.empty()) {
    out.line("");
    out.comment("The error estimate's companion integrator (its declarations are in " + header_name + ").");
    out.block(companion);
  }
  std::vector<graph::NodeId> roots = ctx.fns.values;
  for (const auto& e : ctx.fns.jac) roots.push_back(e.node);
  for (const OutputGroupPlan& g : plans) {
    roots.insert(roots.end(), g.group->values.begin(), g.group->values.end());
    for (const auto& e : g.jac) roots.push_back(e.node);
  }
  std::vector<graph::Op> ops = ops_used(m.graph, roots);
  ops.insert(ops.end(), step.math.begin(), step.math.end());
  bool libm = false;
  for (graph::Op op : ops) libm = libm || CPrinter::needs_libm(op);
  if (libm) out.line("#include <math.h>");
  out.line("");
  out.block(ctx.pr.math_preamble(ops));
  out.line("#define " + ctx.macro("PIVOT_ABS") + "(v) ((v) < 0 ? -(v) : (v))");
  out.line("");
  out.block(ctx.pr.separate_definition());
  out.line("");
  out.block(ctx.pr.nonfinite_function());
  out.line("");
  emit_model_functions(m, ctx.fns, ctx.tableau.is_explicit() && ctx.sensitivities(),
                       ctx.nz() > 0 && !ctx.tableau.is_explicit(), ctx.pr, out);
  out.block(step.functions.str());
  outputs.emit_functions(out);
  out.block(step.after_outputs.str());
  emit_integrate(ctx, step, outputs, plans, out);
}

}  // namespace irkgen::codegen
