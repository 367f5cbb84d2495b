#include "codegen/step/algebraic.h"

#include <stdexcept>

namespace irkgen::codegen {

Pattern algebraic_pattern(const ModelFunctions& f) {
  Pattern p(static_cast<std::size_t>(f.nz), std::vector<bool>(static_cast<std::size_t>(f.nz), false));
  for (int q = 0; q < f.nz; ++q)
    for (int c = 0; c < f.nz; ++c) p[q][c] = f.entry(f.nx + q, f.z_column(c)) != nullptr;
  return p;
}

AlgebraicSystem::AlgebraicSystem(const EmitContext& ctx) : ctx_(ctx) {
  const ModelFunctions& f = ctx.fns;
  const int nz = f.nz;
  varying_ = f.varying - f.algebraic_slots_begin;
  n_varying_ = static_cast<int>(varying_algebraic_entries(f, true).size());
  const Pattern p = algebraic_pattern(f);
  std::vector<std::vector<long double>> a(static_cast<std::size_t>(nz), std::vector<long double>(static_cast<std::size_t>(nz), 0));
  constant_ = true;
  for (int q = 0; q < nz; ++q) {
    labels_.push_back(q);
    for (int c = 0; c < nz; ++c)
      if (const ModelFunctions::Entry* e = f.entry(f.nx + q, f.z_column(c))) {
        constant_ = constant_ && e->constant;
        a[q][c] = e->value;
      }
  }
  if (constant_) {
    if (!constant_lu_.factorise(a)) throw std::invalid_argument("d g/d z of the algebraic equations is singular");
  } else {
    plan_ = plan_lu(p);
  }
}

bool AlgebraicSystem::corrects_end_point() const { return !ctx_.tableau.stiffly_accurate(); }

void AlgebraicSystem::add_memory(std::vector<MemoryMember>& memory) const {
  const int nz = ctx_.nz();
  if (!constant_) {
    memory.push_back({"real", "alg_lu", nz * nz, "LU factors of N = dg/dz (thesis Alg. 4.1, line 14)"});
    memory.push_back({"int", "alg_perm", nz, "row permutation of N's factors"});
    memory.push_back({"real", "alg_dinv", nz, "reciprocals of the diagonal of N's U"});
  }
  if (varying_ > 0)
    memory.push_back({"real", "alg_jac", varying_,
                      chooses_entries() ? "varying entries of dg/d(x, u, p, z): N's where N was last evaluated, "
                                          "the others where the sensitivities last needed them"
                                        : "varying entries of dg/d(x, u, p, z) where N was evaluated"});
  memory.push_back({"real", "alg_correction", 1,
                    "size of the last consistency correction of z0, max |dz_i| / (1 + |z_i|)"});
}

void AlgebraicSystem::matrix_call(CodeWriter& out, const std::string& t, bool full) const {
  if (varying_ == 0) return;            // N and dg/dw are constants
  if (!full && n_varying_ == 0) return;  // N is
  const std::string entries = !chooses_entries() ? "" : full ? ", 1" : ", 0";
  out.line("status = " + ctx_.name("alg_matrix") + "(mem, " + t + ", u, p" + entries + ");");
  out.line("if (status != " + ctx_.macro("STATUS_OK") + ") return status;");
}

void AlgebraicSystem::emit_matrix(CodeWriter& out) const {
  if (varying_ == 0) return;
  const int nz = ctx_.nz(), nx = ctx_.nx();
  const std::string r = ctx_.pr.real();
  const std::string evaluated = chooses_entries() ? "Evaluates N = dg/dz, with `full` all of dg/d(x, u, p, z), at "
                                                    "(t, x, z)"
                                                  : "Evaluates dg/d(x, u, p, z) at (t, x, z)";
  out.comment(evaluated + (constant_ ? " (N itself is constant)." : " and factorises N."));
  out.line("static int " + ctx_.name("alg_matrix") + "(" + ctx_.name("memory") + "* mem, " + r + " t, const " + r +
           "* u, const " + r + "* p" + (chooses_entries() ? ", int full" : "") + ")");
  out.open("");
  out.line(r + "* const jac = mem->alg_jac;");
  if (!constant_ && ctx_.options.profile) out.line("int status;");
  profiled(ctx_, Phase::Jacobian, out, [&] {
    const std::string arguments = "(t, mem->x, mem->z, u, p, jac);";
    if (!chooses_entries()) {
      out.line(ctx_.name("alg_jac") + arguments);
      return;
    }
    out.open("if (full)");
    out.line(ctx_.name("alg_jac") + arguments);
    out.close();
    out.open("else");
    out.line(ctx_.name("alg_jac_z") + arguments);
    out.close();
  });
  if (!constant_) {
    for (int q = 0; q < nz; ++q)
      for (int c = 0; c < nz; ++c)
        if (plan_.fill[q][c]) {
          LinearCombination v(ctx_);
          v.add_jacobian(1, -ctx_.fns.algebraic_slots_begin, nx + q, ctx_.fns.z_column(c));
          out.line(element("mem->alg_lu", q * nz + c) + " = " + v.str() + ";");
        }
    for (int q = 0; q < nz; ++q) out.line(element("mem->alg_perm", q) + " = " + std::to_string(q) + ";");
    const std::string factorize = ctx_.name("alg_lu_factorize") + "(mem->alg_lu, mem->alg_perm, mem->alg_dinv)";
    if (!ctx_.options.profile) {
      out.line("return " + factorize + ";");
    } else {
      profiled(ctx_, Phase::Factorization, out, [&] { out.line("status = " + factorize + ";"); });
      out.line("return status;");
    }
  } else {
    out.line("return " + ctx_.macro("STATUS_OK") + ";");
  }
  out.close();
  out.line("");
}

void AlgebraicSystem::emit_solve(CodeWriter& out) const {
  if (constant_) {
    profiled(ctx_, Phase::Solve, out,
             [&] { emit_lu_solve(constant_factors(constant_lu_, labels_, ctx_.pr), labels_, ctx_.pr, out); });
    return;
  }
  open_factors(out);
  profiled(ctx_, Phase::Solve, out, [&] { emit_lu_solve(runtime_factors(plan_, 0, 0), labels_, ctx_.pr, out); });
  out.close();
}

void AlgebraicSystem::open_factors(CodeWriter& out) const {
  const std::string r = ctx_.pr.real();
  bool off_diagonal = false;
  for (int q = 0; q < plan_.m; ++q)
    for (int c = 0; c < plan_.m; ++c) off_diagonal = off_diagonal || (q != c && plan_.fill[q][c]);
  out.open("");
  if (off_diagonal) out.line("const " + r + "* const lu = mem->alg_lu;");
  out.line("const int* const perm = mem->alg_perm;");
  out.line("const " + r + "* const dinv = mem->alg_dinv;");
}

void AlgebraicSystem::emit_newton(CodeWriter& out) const {
  const int nz = ctx_.nz();
  const std::string r = ctx_.pr.real();
  out.comment("One Newton iteration on 0 = g(t, x, z) for z with the factors of N in memory; returns the "
              "correction's size max |dz_i| / (1 + |z_i|).");
  out.line("static " + r + " " + ctx_.name("alg_newton") + "(" + ctx_.name("memory") + "* mem, " + r + " t, const " +
           r + "* u, const " + r + "* p)");
  out.open("");
  out.line(r + " b[" + std::to_string(nz) + "];");
  out.line(r + " size, correction = " + ctx_.lit(0) + ";");
  out.line("int i;");
  out.line(ctx_.name("alg") + "(t, mem->x, mem->z, u, p, b);");
  emit_solve(out);
  out.open("for (i = 0; i < " + std::to_string(nz) + "; ++i)");
  out.line("mem->z[i] -= b[i];");
  out.line("size = " + ctx_.macro("PIVOT_ABS") + "(b[i]) / (" + ctx_.lit(1) + " + " + ctx_.macro("PIVOT_ABS") +
           "(mem->z[i]));");
  out.line("if (!(size <= correction)) correction = size;");
  out.close();
  out.line("return correction;");
  out.close();
  out.line("");
}

void AlgebraicSystem::emit_sensitivities(CodeWriter& out) const {
  const int nx = ctx_.nx(), nz = ctx_.nz(), nw = ctx_.nw();
  const ModelFunctions& f = ctx_.fns;
  const std::string r = ctx_.pr.real();
  out.comment("dz/dw = -N^-1 (dg/dx dx/dw + dg/dw) (thesis eq. 4.17) with N and dg where alg_matrix evaluated "
              "them: the corrected end point, or the consistent z0.");
  out.line("static void " + ctx_.name("alg_sensitivities") + "(" + ctx_.name("memory") + "* mem)");
  out.open("");
  if (varying_ > 0) out.line("const " + r + "* const jac = mem->alg_jac;");
  out.line("const " + r + "* const sens = mem->sens;");
  for (int w = 0; w < nw; ++w) {
    bool used = false;
    for (int q = 0; q < nz; ++q) used = used || f.sens[static_cast<std::size_t>(nx + q)][static_cast<std::size_t>(w)];
    if (!used) continue;
    out.open("");
    out.comment("direction w = " + std::to_string(w));
    out.line(r + " b[" + std::to_string(nz) + "];");
    for (int q = 0; q < nz; ++q) {
      LinearCombination v(ctx_);
      for (int c = 0; c < nx; ++c)
        if (f.sens[static_cast<std::size_t>(c)][static_cast<std::size_t>(w)])
          v.add_jacobian(-1, -f.algebraic_slots_begin, nx + q, c, element("sens", c * nw + w));
      if (w >= nx) v.add_jacobian(-1, -f.algebraic_slots_begin, nx + q, w);
      out.line(element("b", q) + " = " + v.str() + ";");
    }
    emit_solve(out);
    for (int q = 0; q < nz; ++q) out.line(element("mem->sens_z", q * nw + w) + " = " + element("b", q) + ";");
    out.close();
  }
  out.close();
  out.line("");
}

void AlgebraicSystem::emit_functions(CodeWriter& out) const {
  if (!constant_) emit_lu_factorize(plan_, ctx_.pr, ctx_.name("alg_lu_factorize"), "N = dg/dz",
                                    ctx_.options.max_function_lines, out);
  emit_matrix(out);
  emit_newton(out);
  const std::string r = ctx_.pr.real();
  out.comment("Makes z consistent at (t0, x0) before the first step: at most " + std::to_string(ctx_.options.alg_init) +
              " Newton iterations on 0 = g(t0, x0, z) from the caller's z0, N refactorised in each, ending at a "
              "correction below CONSISTENCY_CONVERGED; STATUS_INCONSISTENT unless the last correction is below "
              "CONSISTENCY_TOL.");
  out.line("static int " + ctx_.name("consistent_z") + "(" + ctx_.name("memory") + "* mem, " + r + " t, const " + r +
           "* u, const " + r + "* p)");
  out.open("");
  out.line(r + " correction = " + ctx_.lit(0) + ";");
  out.line("int i;");
  if (n_varying_ > 0) out.line("int status;");
  out.open("for (i = 0; i < " + std::to_string(ctx_.options.alg_init) + "; ++i)");
  matrix_call(out, "t", false);
  out.line("correction = " + ctx_.name("alg_newton") + "(mem, t, u, p);");
  if (!ctx_.options.worst_path) out.line("if (correction <= " + ctx_.macro("CONSISTENCY_CONVERGED") + ") break;");
  out.close();
  out.line("mem->alg_correction[0] = correction;");
  emit_finite_check(ctx_, "mem->z", ctx_.nz(), out);
  out.line("return correction <= " + ctx_.macro("CONSISTENCY_TOL") + " ? " + ctx_.macro("STATUS_OK") + " : " +
           ctx_.macro("STATUS_INCONSISTENT") + ";");
  out.close();
  out.line("");
  if (ctx_.sensitivities() && (corrects_end_point() || ctx_.z0_sensitivities)) emit_sensitivities(out);
  if (ctx_.adjoint() && corrects_end_point()) emit_adjoint(out);
}

void AlgebraicSystem::emit_adjoint(CodeWriter& out) const {
  const int nx = ctx_.nx(), nz = ctx_.nz(), nw = ctx_.nw();
  const std::string r = ctx_.pr.real();
  out.comment("The adjoint of z(T), corrected on 0 = g(T, x(T), z) (thesis eq. 4.17 transposed): N^T nu = lambda_z, "
              "then adj -= dg/d(x, u, p)^T nu, with N and dg where alg_matrix evaluated them last: the call's last "
              "corrected point.");
  out.line("static void " + ctx_.name("alg_adjoint") + "(const " + ctx_.name("memory") + "* mem, " + r + "* adj" +
           (ctx_.hessian() ? ", " + r + "* nu" : "") + ")");
  out.open("");
  if (varying_ > 0) out.line("const " + r + "* const jac = mem->alg_jac;");
  out.line(r + " b[" + std::to_string(nz) + "];");
  for (int q = 0; q < nz; ++q) out.line(element("b", q) + " = " + element("mem->lambda", nx + q) + ";");
  if (constant_) {
    emit_constant_transposed_solve(constant_lu_, labels_, ctx_.pr, out);
  } else {
    open_factors(out);
    emit_lu_transposed_solve(plan_, 0, 0, labels_, ctx_.pr, out);
    out.close();
  }
  for (int c = 0; c < nw; ++c) {
    LinearCombination v(ctx_);
    v.add(element("adj", c));
    for (int q = 0; q < nz; ++q) v.add_jacobian(-1, -ctx_.fns.algebraic_slots_begin, nx + q, c, element("b", q));
    out.line(element("adj", c) + " = " + v.str() + ";");
  }
  if (ctx_.hessian())  // for the end point's second-order term (adjoint/hessian.h)
    for (int q = 0; q < nz; ++q) out.line(element("nu", q) + " = " + element("b", q) + ";");
  out.close();
  out.line("");
}

void AlgebraicSystem::emit_consistency(CodeWriter& out) const {
  out.line("status = " + ctx_.name("consistent_z") + "(mem, t0, u, p);");
  out.line("if (status != " + ctx_.macro("STATUS_OK") + ") return status;");
  if (!ctx_.z0_sensitivities) return;
  out.comment("dz_0/dw of the consistent z0 (thesis eq. 4.17 at t0): the first step's continuous output of z "
              "interpolates from it.");
  matrix_call(out, "t0", true);
  out.line(ctx_.name("alg_sensitivities") + "(mem);");
}

void AlgebraicSystem::emit_end_point(CodeWriter& out) const {
  const std::string t_end = "t + " + ctx_.macro("STEP_SIZE");
  const int iterations = ctx_.options.alg_newton;
  if (!corrects_end_point()) return;
  out.comment("z_{n+1}: " + std::to_string(iterations) + " Newton iteration(s) on 0 = g(t_{n+1}, x_{n+1}, z) from "
              "the prediction (thesis eq. 4.3d, Alg. 4.1 lines 12-16), N factorised at the prediction: the "
              "previous step's N would converge only linearly." +
              (ctx_.sensitivities() ? " N at the corrected point then gives dz/dw (lines 17-19)." : ""));
  if (iterations > 0) matrix_call(out, t_end, false);
  for (int i = 0; i < iterations; ++i) out.line("(void)" + ctx_.name("alg_newton") + "(mem, " + t_end + ", u, p);");
  emit_finite_check(ctx_, "mem->z", ctx_.nz(), out);
  if (ctx_.sensitivities()) {
    matrix_call(out, t_end, true);
    out.line(ctx_.name("alg_sensitivities") + "(mem);");
  }
  if (ctx_.adjoint() && varying_ > 0) {
    out.comment("--sens adjoint: N and dg at the call's last corrected point, for " + ctx_.name("alg_adjoint") + ".");
    out.open("if (step == " + ctx_.macro("STEPS") + " - 1)");
    matrix_call(out, t_end, true);
    out.close();
  }
}

}  // namespace irkgen::codegen
