#include "codegen/budget/executed.h"

#include <algorithm>

#include "codegen/collocation/newton_system.h"

namespace irkgen::codegen {

long filled(const Pattern& fill) {
  long n = 0;
  for (const auto& row : fill)
    for (bool b : row) n += b;
  return n;
}

long stage_state_terms(const EmitContext& ctx) {
  long terms = 0;
  for (int i = 0; i < ctx.stages(); ++i)
    for (int j = 0; j < ctx.stages(); ++j) terms += ctx.tableau.a(i, j) != 0 ? ctx.nx() : 0;
  return terms;
}

// The sensitivities are specialised to the unknowns each direction reaches:
// `directions` of them on average reach every state.
Executed executed(const EmitContext& ctx, const NewtonStructure* newton, const Pieces& p, const Programs& programs,
                  long linear_algebra, long output_flops) {
  const long s = ctx.stages(), nw = ctx.nw(), nx = ctx.nx(), nz = ctx.nz(), nk = ctx.nk();
  const long la = linear_algebra;
  const long stage_terms = stage_state_terms(ctx);
  const long stage_states = la * stage_terms;
  const double directions = ctx.sensitivities() ? static_cast<double>(p.sens_entries) / ctx.ny() : 0;
  auto per_direction = [&](double flops) { return la * static_cast<long>(directions * flops); };
  const long inputs = la * (1 + nx + nz + ctx.model.nu() + ctx.model.np());
  const long advance = la * (2 * nx * s + nx) + per_direction(2 * nx * s);
  long step = 0, first = 0;
  long worst_extra = 0;  // what the worst path adds to a call
  if (!newton) {
    const long stage_flops = 2 * stage_states + s * (ctx.sensitivities() ? programs.jacobian : programs.values);
    step = stage_flops + advance + per_direction(2 * stage_terms + 2 * s * p.state_entries);
    // --sens adjoint: the sweep's stage states, Jacobians and transposed products per stage.
    if (ctx.adjoint()) step += 2 * stage_states + s * programs.jacobian + la * 2 * s * (p.state_entries + 2 * nx);
  } else {
    const long L = ctx.options.newton;
    const long solve_flops = 2 * p.solve_terms + p.rows;  // one solve with M
    const long solve = la * solve_flops;
    const long iteration =
        2 * stage_states + s * programs.values + la * (2 * nk + (ctx.newton_check() ? 4 * nk + 2 : 0)) + solve;
    const long jacobians = newton->one_jacobian ? 1 : s;  // df/dx per matrix
    const long matrix = 2 * stage_states + jacobians * programs.jacobian +
                        la * (p.fill + 2 * p.schur_terms + 2 * p.lu_flops + 2 * p.rows);
    const long rhs = 2 * s * (p.state_entries + ctx.ny());
    const long extrapolation = extrapolates_stages(ctx) ? 2 * nk * s : 0;
    step = L * iteration + matrix + advance + la * extrapolation;
    // --error-estimate by an embedded pair: its difference, one filtering solve and the sums.
    if (ctx.estimates_by_embedded_pair()) step += la * (2 * nx * s + nk + 2 * nx) + solve;
    switch (ctx.options.sens) {
      case Sensitivities::IftR: step += per_direction(rhs + solve_flops - 2 * p.folded_saving); break;
      case Sensitivities::Ift: step += matrix + per_direction(rhs + solve_flops - 2 * p.folded_saving); break;
      case Sensitivities::IndAd:
        step += s * programs.jacobian +
                L * per_direction(rhs + solve_flops + 2 * s * nx * (s + 1) + 2 * nk) +
                per_direction(extrapolation);
        break;
      case Sensitivities::Fd: {  // every used direction repeats the whole iteration
        long used = 0;
        for (int w = 0; w < nw; ++w) used += ctx.fns.direction_used(w);
        step += used * (L * iteration + la * (3 * nk + extrapolation));
        break;
      }
      case Sensitivities::Adjoint: break;  // below
      case Sensitivities::None: break;
    }
    // The sweep of --sens adjoint and --hessian: its transposed solve and
    // lambda^T dF/dw, and the kept factors.
    if (ctx.adjoint()) step += solve_flops + la * (2 * s * p.state_entries + 2 * nk + p.fill + 2 * p.rows);
    // The worst path: every step's NEWTON_RECOVER recoveries, each a matrix
    // and an iteration, and with IFT-R the refactorisation at the initial
    // guess of every step after a recovered one.
    // With the stages in sequence each implicit stage recovers on its own:
    // its share of an iteration, and its blocks' matrix, which with one
    // Jacobian per matrix is the whole matrix.
    long implicit_stages = 0;
    for (int i = 0; i < s; ++i) implicit_stages += !explicit_stage(ctx, i);
    const long recovery_matrices = solves_stages_in_sequence(ctx) && newton->one_jacobian ? implicit_stages : 1;
    if (ctx.newton_check() && ctx.options.newton_recover > 0) {
      const long steps = ctx.options.steps;
      worst_extra = steps * ctx.options.newton_recover * (recovery_matrices * matrix + iteration) +
                    (ctx.factorises_converged_stages() ? (steps - 1) * matrix : 0);
    }
    first = std::max(ctx.options.newton_init, 1) * recovery_matrices * matrix + ctx.options.newton_init * iteration;
    if (p.start_shares_jacobian) first -= (s - 1) * programs.jacobian;  // one stage's Jacobian at the start
    if (nz > 0) {  // Newton iterations on g(z) = 0 with N = dg/dz, then dz/dw once
      const long algebraic_iteration = programs.algebraic_iteration + la * 2 * p.algebraic_lu_flops;
      // dz/dw per direction: dg/dx dx/dw over dg's state entries, then a
      // solve with N's factors (about one multiply-add per factor entry).
      long algebraic_state_entries = 0;
      for (const ModelFunctions::Entry& entry : ctx.fns.jac) algebraic_state_entries += entry.row >= nx && entry.col < nx;
      const long algebraic_sensitivities =
          per_direction(2 * (algebraic_state_entries + p.algebraic_factor_entries));
      // The consistency iterations end once a correction is at rounding level:
      // the second when g is linear in z, from a guess about the fourth otherwise.
      const int typical = std::min(ctx.options.alg_init, p.linear_in_z ? 2 : 4);
      first += typical * algebraic_iteration + algebraic_sensitivities;
      worst_extra += (ctx.options.alg_init - typical) * algebraic_iteration;
      // The end point's dz/dw reads all of dg, evaluated at the corrected point.
      if (!ctx.tableau.stiffly_accurate())
        step += ctx.options.alg_newton * algebraic_iteration + algebraic_sensitivities +
                (ctx.sensitivities() ? programs.algebraic_jacobian + la * 2 * p.algebraic_lu_flops : 0);
    }
  }
  Executed e;
  e.nominal = inputs + first + ctx.options.steps * step + la * output_flops;
  e.worst = e.nominal + worst_extra;
  return e;
}

}  // namespace irkgen::codegen
