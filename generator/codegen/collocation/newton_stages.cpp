// The stage-by-stage Newton of a step whose A is lower triangular (a DIRK,
// newton_system.h's solves_stages_in_sequence): the matrix of one stage's
// blocks, one stage's iteration and the solves restricted to a stage.
#include "codegen/collocation/newton_system.h"

namespace irkgen::codegen {

bool solves_stages_in_sequence(const EmitContext& ctx) { return ctx.tableau.is_diagonally_implicit(); }

bool explicit_stage(const EmitContext& ctx, int i) { return ctx.fns.ode_form && ctx.tableau.a(i, i) == 0; }

bool extrapolates_stages(const EmitContext& ctx) {
  return ctx.options.init == Init::Extrapolate && ctx.stages() > 1 &&
         !(solves_stages_in_sequence(ctx) && explicit_stage(ctx, 0));
}

void NewtonSystem::stage_matrix_call(CodeWriter& out, const std::string& t, const std::string& stage) const {
  out.line("status = " + ctx_.name("stage_matrix") + "(mem, " + t + ", u, p, " + stage + ");");
  out.line("if (status != " + ctx_.macro("STATUS_OK") + ") return status;");
}

std::string NewtonSystem::stage_iteration_call(const std::string& t, const std::string& stage) const {
  return ctx_.name("newton_iteration") + "(mem, " + t + ", u, p, " + stage + ")";
}

// With one Jacobian per matrix, a stage's matrix is every stage's: df/dx at
// that stage, copied, and the one factorisation. Else stage i's Jacobian
// and the factorisations of its own blocks.
void NewtonSystem::stage_matrices(const std::vector<std::vector<std::string>>& assembly, CodeWriter& out) const {
  const std::string r = ctx_.pr.real();
  const int s = ctx_.stages();
  const bool one = newton_.one_jacobian;
  // The run-time blocks a stage's matrix factorises: with one Jacobian all
  // of them (after the Jacobian's switch), else the stage's own.
  auto stage_blocks = [&](int i) {
    std::vector<std::size_t> blocks;
    for (std::size_t b = 0; b < newton_.blocks.size(); ++b)
      if (newton_.blocks[b].runtime() && (one || newton_.blocks[b].stages.front() == i)) blocks.push_back(b);
    return blocks;
  };
  const std::vector<std::size_t> every_block = stage_blocks(-1);  // with one Jacobian
  // The stages P_stage_matrix takes: those iterated (their recoveries), and
  // without one Jacobian every stage (P_newton_matrix's).
  std::vector<int> stages;
  for (int i = 0; i < s; ++i)
    if (!one || !explicit_stage(ctx_, i) || i == s - 1) stages.push_back(i);
  out.comment(std::string("Evaluates the Jacobian at stage X_i = x_n + h sum_j a_ij k_j of the current iterate and ") +
              (one ? "assembles and factorises the one matrix I - h gamma df/dx of every stage's blocks (--sens " +
                         std::string(ctx_.options.sens == Sensitivities::None ? "none" : "other than ift-r and ift") +
                         ": df/dx copied to every stage)"
                   : std::string("assembles and factorises the diagonal blocks of stage i, ") +
                         (ctx_.fns.ode_form ? "I - h a_ii df/dx (thesis eq. 2.48)" : "dF_i/dK_i (thesis eq. 4.5)")) +
              ".");
  out.line("static int " + ctx_.name("stage_matrix") + "(" + ctx_.name("memory") + "* mem, " + r + " t, const " + r +
           "* u, const " + r + "* p, int stage)");
  out.open("");
  out.line(r + " X[" + std::to_string(ctx_.nx()) + "];");
  bool factorizes = false;
  for (int i : stages) factorizes = factorizes || !stage_blocks(i).empty();
  if (factorizes) out.line(r + "* const lu = mem->lu;");
  if (ctx_.varying() > 0) out.line(r + "* const jac = mem->jac;");
  if (factorizes) out.line("int status;");
  if (ctx_.varying() == 0) out.line("(void)X; (void)t; (void)u; (void)p;");
  if (ctx_.varying() == 0 && !factorizes) out.line("(void)mem;  /* M is constant: factorised at generation time */");
  out.open("switch (stage)");
  for (int i : stages) {
    out.open("case " + std::to_string(i) + ":");
    if (ctx_.varying() > 0) {
      emit_stage_state(ctx_, i, "mem->x", "mem->k", out);
      if (one) {
        out.open("");
        copied_jacobian(i, "X", out);
        out.close();
      } else {
        profiled(ctx_, Phase::Jacobian, out, [&] {
          emit_jacobian_at(ctx_.model, ctx_.fns, ctx_.pr, stage_arguments(i, "mem->k"), "jac", i * ctx_.varying(), out);
        });
      }
    }
    if (!one)
      for (std::size_t b : stage_blocks(i)) factorize_block(b, assembly[b], out);
    out.line("break;");
    out.close();
  }
  out.close();
  if (one)
    for (std::size_t b : every_block) factorize_block(b, assembly[b], out);
  out.line("return " + ctx_.macro("STATUS_OK") + ";");
  out.close();
  out.line("");

  out.comment(std::string("M's diagonal blocks at the current stages: ") +
              (one ? "the matrix at the last stage (one Jacobian and one factorisation for every stage)."
                   : "every stage's Jacobian and the factorisations of its blocks."));
  out.line("static int " + ctx_.name("newton_matrix") + params());
  out.open("");
  out.line("int status;");
  for (int i = one ? s - 1 : 0; i < s; ++i) stage_matrix_call(out, "t", std::to_string(i));
  out.line("return " + ctx_.macro("STATUS_OK") + ";");
  out.close();
  out.line("");
}

NewtonSystem::SolveUses NewtonSystem::emit_stage_solve(int stage, CodeWriter& out) const {
  SolveUses uses, none_uses;
  CodeWriter none;
  emit_solve_parts(std::vector<bool>(static_cast<std::size_t>(ctx_.ny()), true), false, newton_.blocks.size(), uses,
                   out, none_uses, none, nullptr, stage);
  return uses;
}

void NewtonSystem::last_stage_solve(CodeWriter& out) const {
  CodeWriter body;
  const SolveUses uses = emit_stage_solve(ctx_.stages() - 1, body);
  solve_function("last_stage_solve",
                 "Solves the last stage's blocks of M in place, b of the other stages zero (the embedded error "
                 "estimate's filter, generator/codegen/outputs/error_estimate.h).",
                 body, uses, "the last stage's blocks are the identity", out);
}

// One iteration of one stage, the earlier stages converged: F_i(k_i) = 0
// solved with the stage's blocks; an explicit stage takes k_i = f(X_i).
void NewtonSystem::stage_iteration(CodeWriter& out) const {
  const bool checked = ctx_.newton_check();
  const int ny = ctx_.ny();
  const std::string r = ctx_.pr.real();
  bool any_explicit = false;
  for (int i = 0; i < ctx_.stages(); ++i) any_explicit = any_explicit || explicit_stage(ctx_, i);
  out.comment(std::string("One modified Newton iteration on stage i's equations F_i(K_i) = 0, the earlier stages "
                          "converged: ") +
              (ctx_.fns.ode_form ? "F_i = k_i - f(t_n + c_i h, X_i) (thesis eq. 2.46)"
                                 : "rows (f(t_n + c_i h, k_i, X_i, Z_i), g(t_n + c_i h, X_i, Z_i)) (thesis eq. 4.3a-b; "
                                   "explicit rows as k_i - f)") +
              " with the factors of stage i's blocks of M already in memory (Alg. 2.4, stage by stage)." +
              (any_explicit ? " An explicit stage (a_ii = 0) is k_i = f(t_n + c_i h, X_i) at once." : "") +
              (checked ? " Returns the correction's squared size q = |delta_i|^2 / (1 + |K_i|^2) (0 for an explicit "
                         "stage)."
                       : ""));
  out.line("static " + (checked ? r : std::string("void")) + " " + ctx_.name("newton_iteration") + "(" +
           ctx_.name("memory") + "* mem, " + r + " t, const " + r + "* u, const " + r + "* p, int stage)");
  out.open("");
  out.line(r + " X[" + std::to_string(ctx_.nx()) + "];");
  out.line(r + " f[" + std::to_string(ny) + "];");
  out.line(r + " b[" + std::to_string(ctx_.nk()) + "];  /* stage i's correction at b[i*" + std::to_string(ny) +
           " + r] */");
  if (checked) out.line(r + " correction = " + ctx_.lit(0) + ", size = " + ctx_.lit(0) + ";");
  out.line(r + "* const k = mem->k;");
  CodeWriter cases;
  SolveUses uses;
  for (int i = 0; i < ctx_.stages(); ++i) {
    cases.open("case " + std::to_string(i) + ":");
    emit_stage_state(ctx_, i, "mem->x", "k", cases);
    emit_values_at(ctx_.model, ctx_.fns, ctx_.pr, stage_arguments(i, "k"), "f", 0, cases);
    if (explicit_stage(ctx_, i)) {
      for (int q = 0; q < ny; ++q) cases.line(element("k", i * ny + q) + " = " + element("f", q) + ";");
      cases.line("break;");
      cases.close();
      continue;
    }
    for (int q = 0; q < ny; ++q)
      cases.line(element("b", i * ny + q) + " = " +
                 (ctx_.fns.explicit_row[static_cast<std::size_t>(q)] ? element("k", i * ny + q) + " - " : "") +
                 element("f", q) + ";");
    CodeWriter solve;
    const SolveUses stage_uses = emit_stage_solve(i, solve);
    uses.jac = uses.jac || stage_uses.jac;
    uses.factors = uses.factors || stage_uses.factors;
    uses.lu = uses.lu || stage_uses.lu;
    profiled(ctx_, Phase::Solve, cases, [&] { cases.block(solve.str()); });
    for (int q = 0; q < ny; ++q) {
      const int u = i * ny + q;
      cases.line(element("k", u) + " -= " + element("b", u) + ";");
      if (!checked) continue;
      cases.line("correction += " + element("b", u) + " * " + element("b", u) + ";");
      cases.line("size += " + element("k", u) + " * " + element("k", u) + ";");
    }
    cases.line("break;");
    cases.close();
  }
  declare_factors(uses, out);
  out.open("switch (stage)");
  out.block(cases.str());
  out.close();
  if (checked) out.line("return correction / (" + ctx_.lit(1) + " + size);");
  out.close();
  out.line("");
}

}  // namespace irkgen::codegen
