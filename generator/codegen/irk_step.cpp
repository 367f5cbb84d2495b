// Collocation step (thesis Alg. 2.4, 4.1) with the sensitivity schemes of
// thesis chapter 3: IFT-R (3.1.1), IFT (3.1), IND-AD (3.2.2, eq. 3.12) and
// IND by finite differences (3.2.1).
#include <algorithm>

#include <memory>

#include "codegen/algebraic.h"
#include "codegen/newton_blocks.h"
#include "codegen/steps.h"

namespace irkgen::codegen {
namespace {

class IrkEmitter {
 public:
  IrkEmitter(const EmitContext& ctx, const NewtonStructure& newton) : ctx_(ctx), newton_(newton) {
    if (ctx.nz() > 0) algebraic_ = std::make_unique<AlgebraicSystem>(ctx);
  }

  StepCode run() {
    StepCode code;
    const int nk = ctx_.nk();
    code.memory = {
        {"real", "x", ctx_.nx(), "state x_n at the start of the current step"},
        {"real", "k", nk, ctx_.nz() == 0 ? "stage derivatives k_i (thesis eq. 2.15): k[i*NX + r]"
                                          : "stage unknowns K_i = (k_i, Z_i) (thesis 4.1.2): k[i*(NX+NZ) + r], "
                                            "der(x) for r < NX, z after"},
    };
    if (ctx_.nz() > 0) code.memory.push_back({"real", "z", ctx_.nz(), "algebraic state z_n"});
    if (ctx_.newton_check())
      code.declarations.line(ctx_.pr.real() + " newton_previous, newton_last;  /* the step's last two Newton corrections */");
    if (newton_.rows > 0) {
      code.memory.push_back({"real", "lu", newton_.lu_size,
                             std::string(qr() ? "Householder QR factors (R above the diagonal, reflectors below, tau "
                                                "on it)"
                                              : "LU factors") +
                                 " of the diagonal blocks of M = dF/dK, block-triangular over " +
                                 newton_.describe(ctx_.model) +
                                 " ({} factorised here, () at generation time, [] identity)"});
      if (!qr())
        code.memory.push_back({"int", "lu_perm", newton_.rows, "row permutations: K index of each factor row"});
      code.memory.push_back({"real", "lu_dinv", newton_.rows, std::string("reciprocals of the diagonals of ") +
                                                                  (qr() ? "R" : "U")});
    }
    if (ctx_.varying() > 0)
      code.memory.push_back({"real", "jac", ctx_.stages() * ctx_.varying(),
                             std::string("varying entries of df/d") +
                                 (ctx_.fns.ode_form ? "(x, u, p)" : "(x, u, p, xdot, z)") + " at each stage: jac[i*" +
                                 std::to_string(ctx_.varying()) + " + slot]"});
    if (ctx_.sensitivities()) {
      code.memory.push_back({"real", "sens", ctx_.nx() * ctx_.nw(), "dx_n/dw, row-major: sens[r*NW + w]"});
      code.memory.push_back({"real", "dk", nk * ctx_.nw(), "dK/dw, column-major: dk[w*NK + k index]"});
      if (ctx_.nz() > 0) code.memory.push_back({"real", "sens_z", ctx_.nz() * ctx_.nw(), "dz_n/dw, row-major: sens_z[r*NW + w]"});
    }
    if (scheme() == Sensitivities::IndAd && ctx_.varying() > 0)
      code.memory.push_back({"real", "jac_sens", ctx_.stages() * ctx_.varying(),
                             "the varying entries of jac at the converged stages, for the IND-AD iterations"});
    if (scheme() == Sensitivities::Fd)
      code.memory.push_back({"real", "k_guess", nk, "the step's initial guess of K, where the perturbed iterations start"});
    if (algebraic_) algebraic_->add_memory(code.memory);
    if (qr() && newton_.rows > 0) code.math.push_back(graph::Op::Sqrt);
    emit_factorizations(code.functions);
    newton_matrix(code.functions);
    newton_solve(code.functions);
    newton_iteration(code.functions);
    switch (scheme()) {
      case Sensitivities::IftR:
      case Sensitivities::Ift: sensitivities(code.functions); break;
      case Sensitivities::IndAd:
        stage_jacobians(code.functions);
        sensitivity_iteration(code.functions);
        break;
      case Sensitivities::Fd:
        if (any_direction()) perturbed_iteration(code.functions);
        finite_differences(code.functions);
        break;
      case Sensitivities::None: break;
    }
    advance(code.functions);
    if (extrapolates()) extrapolate_stages(code.functions);
    if (algebraic_) {
      algebraic_->emit_functions(code.functions);
      algebraic_->emit_consistency(code.before_loop);
    }

    code.before_loop.comment(
        std::string("First step only (thesis Alg. 4.1, lines 2-6): ") +
        (ctx_.nz() > 0 ? "k_i = 0, Z_i = z0" : "K = 0") + ", then " + std::to_string(ctx_.options.newton_init) +
        " extra Newton iteration(s), each with M factorised at the current K.");
    for (int i = 0; i < ctx_.stages(); ++i)
      for (int q = 0; q < ctx_.ny(); ++q)
        code.before_loop.line(element("mem->k", i * ctx_.ny() + q) + " = " +
                              (q < ctx_.nx() ? ctx_.lit(0) : element("mem->z", q - ctx_.nx())) + ";");
    for (int i = 0; i < std::max(ctx_.options.newton_init, 1); ++i) {
      matrix_call(code.before_loop, "t0");
      if (i < ctx_.options.newton_init)
        code.before_loop.line(std::string(ctx_.newton_check() ? "(void)" : "") + ctx_.name("newton_iteration") +
                              "(mem, t0, u, p);");
    }

    if (uses_step_history())
      code.before_loop.line(
          "{ int i; for (i = 0; i < " + std::to_string(nk * ctx_.nw()) +
          "; ++i) mem->dk[i] = " + ctx_.lit(0) + "; }  /* the first guess K does not depend on w */");

    CodeWriter& body = code.solve;
    if (scheme() != Sensitivities::IftR) {
      body.comment("Modified Newton (thesis Alg. 2.4): M at the initial guess of this step.");
      matrix_call(body, "t");
    }
    if (scheme() == Sensitivities::Fd)
      for (int i = 0; i < nk; ++i) body.line(element("mem->k_guess", i) + " = " + element("mem->k", i) + ";");
    newton_iterations(body);
    switch (scheme()) {
      case Sensitivities::IftR:
      case Sensitivities::Ift:
        body.comment(scheme() == Sensitivities::IftR
                         ? "IFT-R (thesis 3.1.1): M at the converged stages gives this step's sensitivities and "
                           "serves the next step's Newton iterations."
                         : "IFT (thesis 3.1, eq. 3.7): M evaluated and factorised again at the converged stages "
                           "for this step's sensitivities.");
        matrix_call(body, "t");
        body.line(ctx_.name("sensitivities") + "(mem);");
        break;
      case Sensitivities::IndAd:
        body.comment("IND-AD (thesis eq. 3.12): " + std::to_string(ctx_.options.newton) +
                     " iterations on dK/dw with the M of the Newton iterations, dF at the converged stages.");
        if (ctx_.varying() > 0) body.line(ctx_.name("stage_jacobians") + "(mem, t, u, p);");
        for (int i = 0; i < ctx_.options.newton; ++i) body.line(ctx_.name("sensitivity_iteration") + "(mem);");
        break;
      case Sensitivities::Fd: body.line(ctx_.name("finite_differences") + "(mem, t, u, p);"); break;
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

  // One factorisation function per distinct block structure.
  void emit_factorizations(CodeWriter& out) {
    std::vector<std::size_t> firsts;  // first block of each distinct structure
    factorization_.assign(newton_.blocks.size(), 0);
    for (std::size_t b = 0; b < newton_.blocks.size(); ++b) {
      if (!newton_.blocks[b].runtime()) continue;
      std::size_t f = 0;
      const NewtonBlock& block = newton_.blocks[b];
      auto same = [&](const NewtonBlock& other) {
        return qr() ? same_structure(other.qr, block.qr) : same_structure(other.plan, block.plan);
      };
      while (f < firsts.size() && !same(newton_.blocks[firsts[f]])) ++f;
      if (f == firsts.size()) firsts.push_back(b);
      factorization_[b] = f;
    }
    for (std::size_t f = 0; f < firsts.size(); ++f) {
      std::string users;
      for (std::size_t b = 0; b < newton_.blocks.size(); ++b)
        if (newton_.blocks[b].runtime() && factorization_[b] == f)
          users += std::string(users.empty() ? "" : ", ") + "the block of " + block_name(ctx_.model, newton_.blocks[b]);
      const NewtonBlock& block = newton_.blocks[firsts[f]];
      if (qr())
        emit_qr_factorize(block.qr, ctx_.pr, factorize_name(f), users, out);
      else
        emit_lu_factorize(block.plan, ctx_.pr, factorize_name(f), users, out);
    }
  }

  // The step's Newton iterations and, with two or more, the divergence check:
  // the last correction not smaller than the one before (and not negligible)
  // means the iteration does not contract. Slow contraction is not flagged: a
  // fixed number of iterations is the method (thesis Alg. 2.4), and its
  // results are still usable.
  void newton_iterations(CodeWriter& body) const {
    const int n = ctx_.options.newton;
    const bool checked = ctx_.newton_check();
    const std::string call = ctx_.name("newton_iteration") + "(mem, t, u, p);";
    for (int i = 0; i < n; ++i)
      body.line(!checked ? call : i == n - 2 ? "newton_previous = " + call : i == n - 1 ? "newton_last = " + call
                                                                                   : "(void)" + call);
    if (!checked) return;
    body.comment("Divergence check: the last correction is not finite, or not smaller than the one before.");
    body.open("if (" + ctx_.pr.nonfinite_condition({"newton_last"}) + " || (newton_last > " +
              ctx_.macro("NEWTON_TOL") + " && newton_last >= newton_previous))");
    body.line("return " + ctx_.macro("STATUS_NEWTON") + ";");
    body.close();
  }

  std::string factorize_name(std::size_t f) const {
    return ctx_.name((qr() ? "qr_factorize_" : "lu_factorize_") + std::to_string(f));
  }

  void matrix_call(CodeWriter& out, const std::string& t) const {
    out.line("status = " + ctx_.name("newton_matrix") + "(mem, " + t + ", u, p);");
    out.line("if (status != " + ctx_.macro("STATUS_OK") + ") return status;");
  }

  std::string params() const {
    const std::string r = ctx_.pr.real();
    return "(" + ctx_.name("memory") + "* mem, " + r + " t, const " + r + "* u, const " + r + "* p)";
  }

  // The varying Jacobian entries at every stage X_i of mem->k, into `jac`.
  void stage_jacobian_calls(const std::string& jac, CodeWriter& out) const {
    for (int i = 0; i < ctx_.stages(); ++i) {
      emit_stage_state(ctx_, i, "mem->x", "mem->k", out);
      profiled(ctx_, Phase::Jacobian, out, [&] {
        out.line(jacobian_function(ctx_.fns, ctx_.pr) + "(" + stage_arguments(i, "mem->k") + ", " + jac + " + " +
                 std::to_string(i * ctx_.varying()) + ");");
      });
    }
  }

  void stage_jacobians(CodeWriter& out) const {
    if (ctx_.varying() == 0) return;
    const std::string r = ctx_.pr.real();
    out.comment("The Jacobian at the converged stages for the IND-AD iterations (thesis eq. 3.12), into jac_sens: "
                "M keeps the entries it was factorised with.");
    out.line("static void " + ctx_.name("stage_jacobians") + params());
    out.open("");
    out.line(r + " X[" + std::to_string(ctx_.nx()) + "];");
    out.line(r + "* const jac_sens = mem->jac_sens;");
    stage_jacobian_calls("jac_sens", out);
    out.close();
    out.line("");
  }

  void newton_matrix(CodeWriter& out) const {
    const std::string r = ctx_.pr.real();
    out.comment(std::string("Evaluates the Jacobian at the stages X_i = x_n + h sum_j a_ij k_j, assembles the "
                            "diagonal blocks of ") +
                (ctx_.fns.ode_form ? "M = I - h A (x) df/dx (thesis eq. 2.48)" : "M = dF/dK (thesis eq. 4.5)") +
                " and factorises them.");
    out.line("static int " + ctx_.name("newton_matrix") + params());
    out.open("");
    out.line(r + " X[" + std::to_string(ctx_.nx()) + "];");
    if (newton_.rows > 0) out.line(r + "* const lu = mem->lu;");
    if (ctx_.varying() > 0) out.line(r + "* const jac = mem->jac;");
    if (newton_.rows > 0) out.line("int status;");
    if (ctx_.varying() > 0) stage_jacobian_calls("jac", out);
    if (ctx_.varying() == 0) out.line("(void)X; (void)t; (void)u; (void)p;");
    if (ctx_.varying() == 0 && newton_.rows == 0) out.line("(void)mem;  /* M is constant: factorised at generation time */");
    for (std::size_t b = 0; b < newton_.blocks.size(); ++b) {
      const NewtonBlock& block = newton_.blocks[b];
      if (!block.runtime()) continue;
      const int m = block.size();
      for (int row = 0; row < m; ++row)
        for (int col = 0; col < m; ++col)
          if (block.fill()[row][col])
            out.line(element("lu", block.lu_offset + row * m + col) + " = " + newton_entry(ctx_, block, row, col) + ";");
      for (int i = 0; i < m && !qr(); ++i)
        out.line(element("mem->lu_perm", block.row_offset + i) + " = " + std::to_string(block.unknowns[i]) + ";");
      const std::string perm = qr() ? "" : ", mem->lu_perm + " + std::to_string(block.row_offset);
      profiled(ctx_, Phase::Factorization, out, [&] {
        out.line("status = " + factorize_name(factorization_[b]) + "(lu + " + std::to_string(block.lu_offset) +
                 perm + ", mem->lu_dinv + " + std::to_string(block.row_offset) + ");");
      });
      out.line("if (status != " + ctx_.macro("STATUS_OK") + ") return status;");
    }
    out.line("return " + ctx_.macro("STATUS_OK") + ";");
    out.close();
    out.line("");
  }

  // M y = b in place, block by block in dependency order: each block first
  // takes the couplings to the blocks already solved (M_BC = -h A (x) J_BC),
  // then solves with its own factors. Only the states marked active can be
  // nonzero in b (and so in y); the others are skipped.
  struct SolveUses {
    bool jac = false;      // reads the jac array
    bool factors = false;  // reads lu, perm and dinv
  };
  SolveUses emit_solve(const std::vector<bool>& active, CodeWriter& out) const {
    const int s = ctx_.stages(), ny = ctx_.ny();
    SolveUses uses;
    for (const NewtonBlock& block : newton_.blocks) {
      if (!active[static_cast<std::size_t>(block.members.front())]) continue;
      for (int i = 0; i < s; ++i)
        for (int row : block.members) {
          LinearCombination v(ctx_);
          bool coupled = false;
          for (int j = 0; j < s; ++j)
            for (int c = 0; c < ny; ++c) {
              if (!active[static_cast<std::size_t>(c)] ||
                  std::find(block.members.begin(), block.members.end(), c) != block.members.end())
                continue;
              newton_terms(ctx_, i, j, row, c, [&](long double coefficient, const ModelFunctions::Entry* e) {
                coupled = true;
                uses.jac = uses.jac || !e->constant;
                v.add_jacobian(-coefficient, i * ctx_.varying(), e->row, e->col, element("b", j * ny + c));
              });
            }
          if (coupled) out.line(element("b", i * ny + row) + " += " + v.str() + ";");
        }
      if (block.constant) emit_lu_solve(constant_factors(block.constant_lu, block.unknowns, ctx_.pr), block.unknowns, ctx_.pr, out);
      if (block.runtime()) {
        uses.factors = true;
        if (qr())
          emit_qr_solve(block.qr, block.lu_offset, block.row_offset, block.unknowns, ctx_.pr, out);
        else
          emit_lu_solve(runtime_factors(block.plan, block.lu_offset, block.row_offset), block.unknowns, ctx_.pr, out);
      }
    }
    return uses;
  }

  // Pointers to what emit_solve's code reads, declared at the start of a block.
  void declare_factors(const SolveUses& uses, CodeWriter& out) const {
    const std::string r = ctx_.pr.real();
    if (uses.factors) {
      out.line("const " + r + "* const lu = mem->lu;");
      if (!qr()) out.line("const int* const perm = mem->lu_perm;");
      out.line("const " + r + "* const dinv = mem->lu_dinv;");
    }
    if (uses.jac) out.line("const " + r + "* const jac = mem->jac;");
  }

  void newton_solve(CodeWriter& out) const {
    const std::string r = ctx_.pr.real();
    CodeWriter body;
    const SolveUses uses = emit_solve(std::vector<bool>(static_cast<std::size_t>(ctx_.ny()), true), body);
    out.comment("Solves M y = b in place (thesis Alg. 2.5) by block forward substitution over the components " +
                newton_.describe(ctx_.model) + ".");
    out.line("static void " + ctx_.name("newton_solve") + "(const " + ctx_.name("memory") + "* mem, " + r + "* b)");
    out.open("");
    declare_factors(uses, out);
    if (!uses.factors && !uses.jac) out.line("(void)mem;");
    if (body.str().empty()) out.line("(void)b;  /* M is the identity */");
    if (!body.str().empty()) profiled(ctx_, Phase::Solve, out, [&] { out.block(body.str()); });
    out.close();
    out.line("");
  }

  // The model function's arguments at stage i of the unknowns in array k.
  std::string stage_arguments(int i, const std::string& k) const {
    const int ny = ctx_.ny();
    return model_arguments(ctx_.fns, stage_time(ctx_, i), k + " + " + std::to_string(i * ny), "X",
                           k + " + " + std::to_string(i * ny + ctx_.nx()));
  }

  void newton_iteration(CodeWriter& out) const {
    const bool checked = ctx_.newton_check();
    const std::string r = ctx_.pr.real();
    newton_iteration(std::string(ctx_.fns.ode_form
                                ? "One modified Newton iteration on F(K) = 0, F_i = k_i - f(t_n + c_i h, X_i) (thesis "
                                  "eq. 2.46 and Alg. 2.4), with the factors of M already in memory."
                                : "One modified Newton iteration on F(K) = 0, rows F_i = (f(t_n + c_i h, k_i, X_i, Z_i), "
                                  "g(t_n + c_i h, X_i, Z_i)) (thesis eq. 4.3a-b and Alg. 2.4; explicit rows as k_i - f), "
                                  "with the factors of M already in memory.") +
                    (checked ? " Returns the correction's squared size q = |delta|^2 / (1 + |K|^2)." : ""),
                "static " + (checked ? r : std::string("void")) + " " + ctx_.name("newton_iteration") + params(),
                true, checked, out);
  }

  // The same iteration from x and K given as arguments, with the factors of
  // the nominal M: the perturbed trajectories of --sens fd (thesis 3.2.1).
  void perturbed_iteration(CodeWriter& out) const {
    const std::string r = ctx_.pr.real();
    newton_iteration("One modified Newton iteration on F(K) = 0 as " + ctx_.name("newton_iteration") +
                         ", for a perturbed x_n, K, u, p, with the factors of the nominal M (thesis 3.2.1).",
                     "static void " + ctx_.name("perturbed_iteration") + "(const " + ctx_.name("memory") +
                         "* mem, const " + r + "* x, " + r + "* k, " + r + " t, const " + r + "* u, const " + r +
                         "* p)",
                     false, false, out);
  }

  // A Newton iteration function whose first line is `head`: on mem->x and
  // mem->k when `nominal`, else on the arguments x and k; returning the
  // correction's size when `checked`.
  void newton_iteration(const std::string& doc, const std::string& head, bool nominal, bool checked,
                        CodeWriter& out) const {
    const int nx = ctx_.nx(), s = ctx_.stages(), nk = ctx_.nk(), ny = ctx_.ny();
    const std::string r = ctx_.pr.real(), x = nominal ? "mem->x" : "x";
    out.comment(doc);
    out.line(head);
    out.open("");
    out.line(r + " X[" + std::to_string(nx) + "];");
    out.line(r + " f[" + std::to_string(ny) + "];");
    out.line(r + " delta[" + std::to_string(nk) + "];");
    if (checked) out.line(r + " correction = " + ctx_.lit(0) + ", size = " + ctx_.lit(0) + ";");
    if (nominal) out.line(r + "* const k = mem->k;");
    for (int i = 0; i < s; ++i) {
      emit_stage_state(ctx_, i, x, "k", out);
      out.line(values_function(ctx_.fns, ctx_.pr) + "(" + stage_arguments(i, "k") + ", f);");
      for (int q = 0; q < ny; ++q)
        out.line(element("delta", i * ny + q) + " = " +
                 (ctx_.fns.explicit_row[static_cast<std::size_t>(q)] ? element("k", i * ny + q) + " - " : "") +
                 element("f", q) + ";");
    }
    out.line(ctx_.name("newton_solve") + "(mem, delta);");
    // Sums of squares: two multiply-adds per unknown, no branch, no libm.
    for (int i = 0; i < nk; ++i) {
      out.line(element("k", i) + " -= " + element("delta", i) + ";");
      if (!checked) continue;
      out.line("correction += " + element("delta", i) + " * " + element("delta", i) + ";");
      out.line("size += " + element("k", i) + " * " + element("k", i) + ";");
    }
    if (checked) out.line("return correction / (" + ctx_.lit(1) + " + size);");
    out.close();
    out.line("");
  }

  void sensitivities(CodeWriter& out) const {
    const int nx = ctx_.nx(), s = ctx_.stages(), nk = ctx_.nk(), nw = ctx_.nw(), ny = ctx_.ny();
    const ModelFunctions& f = ctx_.fns;
    const std::string r = ctx_.pr.real();
    if (!open_sensitivity_function("IFT sensitivities of the stages (thesis eq. 3.7, 4.17): solve M dK/dw = "
                                   "-dF/dx_n dx_n/dw - dF/d(u, p); advance() takes them to the step's end.",
                                   "sensitivities", "(" + ctx_.name("memory") + "* mem)", out))
      return;
    out.line("const " + r + "* const sens = mem->sens;");
    out.line(r + "* const dk = mem->dk;");
    // The right-hand sides read the varying entries of dF/d(x, u, p), the
    // solves' couplings maybe those of dF/d(xdot, z) too.
    bool reads_jac = false;
    for (const ModelFunctions::Entry& e : f.jac) reads_jac = reads_jac || (!e.constant && e.col < nw);
    CodeWriter solves;
    for (int w = 0; w < nw; ++w) {
      if (!ctx_.fns.direction_used(w)) continue;
      const std::vector<bool> active = reached(w);
      CodeWriter solve;
      SolveUses uses = emit_solve(active, solve);
      reads_jac = reads_jac || uses.jac;
      uses.jac = false;  // declared for the whole function
      solves.open("");
      solves.comment("direction w = " + std::to_string(w));
      solves.line(r + "* const b = dk + " + std::to_string(w * nk) + ";");
      declare_factors(uses, solves);
      profiled(ctx_, Phase::Solve, solves, [&] { solves.block(solve.str()); });
      solves.close();
    }
    if (reads_jac) out.line("const " + r + "* const jac = mem->jac;");
    for (int w = 0; w < nw; ++w) {
      if (!ctx_.fns.direction_used(w)) continue;
      for (int i = 0; i < s; ++i)
        for (int q = 0; q < ny; ++q) {
          if (!f.sens[q][w]) continue;  // structurally zero, and never read
          LinearCombination v(ctx_);
          for (int c = 0; c < nx; ++c)
            if (f.sens[c][w]) v.add_jacobian(-f.sign(q), i * ctx_.varying(), q, c, element("sens", c * nw + w));
          if (w >= nx) v.add_jacobian(-f.sign(q), i * ctx_.varying(), q, w);
          out.line(element("dk", w * nk + i * ny + q) + " = " + v.str() + ";");
        }
    }
    // One solve per direction, specialised to the unknowns that direction reaches.
    out.block(solves.str());
    out.close();
    out.line("");
  }

  bool any_direction() const {
    for (int w = 0; w < ctx_.nw(); ++w)
      if (ctx_.fns.direction_used(w)) return true;
    return false;
  }

  // Opens `static void P_<name><params>` under `doc`. When no direction
  // reaches the stages it has nothing to do: its body is closed at once and
  // the result is false.
  bool open_sensitivity_function(const std::string& doc, const std::string& name, const std::string& params,
                                 CodeWriter& out) const {
    out.comment(doc);
    out.line("static void " + ctx_.name(name) + params);
    out.open("");
    if (any_direction()) return true;
    if (params != "(" + ctx_.name("memory") + "* mem)") out.line("(void)t; (void)u; (void)p;");
    out.line("(void)mem;  /* the model depends on no state, control or parameter: dx/dw stays [I 0 0] */");
    out.close();
    out.line("");
    return false;
  }

  // Per used direction w, the stage unknowns it can reach.
  std::vector<bool> reached(int w) const {
    std::vector<bool> active(static_cast<std::size_t>(ctx_.ny()));
    for (int q = 0; q < ctx_.ny(); ++q) active[static_cast<std::size_t>(q)] = ctx_.fns.sens[q][w];
    return active;
  }

  // One IND-AD iteration over every direction (thesis eq. 3.12):
  // dK/dw <- dK/dw - M^-1 (dF/dw + dF/dK dK/dw), with dF at the converged
  // stages (jac_sens) and M the Newton matrix. For stage i and row q,
  // dF_iq = [explicit] dk_iq + sign_q (df_q/dx dX_i + df_q/dw + df_q/dxdot
  // dk_i + df_q/dz dZ_i), where dX_i = dx_n/dw + h sum_j a_ij dk_j.
  void sensitivity_iteration(CodeWriter& out) const {
    const int nx = ctx_.nx(), nz = ctx_.nz(), s = ctx_.stages(), nk = ctx_.nk(), nw = ctx_.nw(), ny = ctx_.ny();
    const ModelFunctions& f = ctx_.fns;
    const std::string r = ctx_.pr.real();
    if (!open_sensitivity_function("One IND-AD iteration (thesis eq. 3.12): dK/dw <- dK/dw - M^-1 (dF/dx_n "
                                   "dx_n/dw + dF/d(u, p) + dF/dK dK/dw), dF at the converged stages, M that of the "
                                   "Newton iterations.",
                                   "sensitivity_iteration", "(" + ctx_.name("memory") + "* mem)", out))
      return;
    CodeWriter directions;
    bool reads_sens = false, reads_jac = false;
    for (int w = 0; w < nw; ++w) {
      if (!f.direction_used(w)) continue;
      const std::vector<bool> active = reached(w);
      auto dk = [&](int i, int c) { return element("dk", w * nk + i * ny + c); };
      CodeWriter residual;
      for (int i = 0; i < s; ++i) {
        for (int c = 0; c < nx; ++c) {
          if (!f.sens[c][w]) continue;
          LinearCombination dx(ctx_);
          dx.add(element("sens", c * nw + w));
          for (int j = 0; j < s; ++j) dx.add(ctx_.h * ctx_.tableau.a(i, j), dk(j, c));
          residual.line(element("dX", c) + " = " + dx.str() + ";");
          reads_sens = true;
        }
        for (int q = 0; q < ny; ++q) {
          if (!active[static_cast<std::size_t>(q)]) continue;
          LinearCombination v(ctx_, "jac_sens");
          if (f.explicit_row[static_cast<std::size_t>(q)]) v.add(dk(i, q));
          const int offset = i * ctx_.varying();
          for (int c = 0; c < nx; ++c) {
            if (!f.sens[c][w]) continue;
            v.add_jacobian(f.sign(q), offset, q, c, element("dX", c));
            v.add_jacobian(f.sign(q), offset, q, f.xdot_column(c), dk(i, c));
          }
          if (w >= nx) v.add_jacobian(f.sign(q), offset, q, w);
          for (int c = 0; c < nz; ++c)
            if (f.sens[nx + c][w]) v.add_jacobian(f.sign(q), offset, q, f.z_column(c), dk(i, nx + c));
          residual.line(element("b", i * ny + q) + " = " + v.str() + ";");
        }
      }
      reads_jac = reads_jac || residual.str().find("jac_sens[") != std::string::npos;
      CodeWriter solve;
      const SolveUses uses = emit_solve(active, solve);
      directions.open("");
      directions.comment("direction w = " + std::to_string(w));
      declare_factors(uses, directions);
      directions.block(residual.str());
      profiled(ctx_, Phase::Solve, directions, [&] { directions.block(solve.str()); });
      for (int i = 0; i < s; ++i)
        for (int q = 0; q < ny; ++q)
          if (active[static_cast<std::size_t>(q)]) directions.line(dk(i, q) + " -= " + element("b", i * ny + q) + ";");
      directions.close();
    }
    if (reads_sens) out.line("const " + r + "* const sens = mem->sens;");
    if (reads_jac) out.line("const " + r + "* const jac_sens = mem->jac_sens;");
    out.line(r + "* const dk = mem->dk;");
    if (reads_sens) out.line(r + " dX[" + std::to_string(nx) + "];");
    out.line(r + " b[" + std::to_string(nk) + "];");
    out.block(directions.str());
    out.close();
    out.line("");
  }

  // IND by finite differences (thesis 3.2.1, eq. 3.8): per direction w the
  // step's Newton iterations run again from K_0 + EPS dK/dw on x_n + EPS
  // dx_n/dw (and u_w or p_w + EPS) with the nominal M, and dK/dw is the
  // difference quotient of the converged stages.
  void finite_differences(CodeWriter& out) const {
    const int nx = ctx_.nx(), nu = ctx_.fns.nu, nk = ctx_.nk(), nw = ctx_.nw(), ny = ctx_.ny();
    const ModelFunctions& f = ctx_.fns;
    const std::string r = ctx_.pr.real(), eps = ctx_.macro("FD_EPS");
    if (!open_sensitivity_function("IND by finite differences (thesis 3.2.1, eq. 3.8): per direction w, this "
                                   "step's " + std::to_string(ctx_.options.newton) +
                                       " Newton iterations from K_0 + FD_EPS dK/dw on x_n + FD_EPS dx_n/dw (or u, p "
                                       "+ FD_EPS e_w) with the nominal M; dK/dw = (K_w - K) / FD_EPS.",
                                   "finite_differences", params(), out))
      return;
    bool perturbs_u = false, perturbs_p = false;
    for (int w = nx; w < nw; ++w)
      if (f.direction_used(w)) (w < nx + nu ? perturbs_u : perturbs_p) = true;
    out.line("const " + r + "* const x = mem->x;");
    out.line("const " + r + "* const k = mem->k;");
    out.line("const " + r + "* const k_guess = mem->k_guess;");
    out.line("const " + r + "* const sens = mem->sens;");
    out.line(r + "* const dk = mem->dk;");
    out.line(r + " xw[" + std::to_string(nx) + "];");
    out.line(r + " kw[" + std::to_string(nk) + "];");
    if (perturbs_u) out.line(r + " uw[" + std::to_string(nu) + "];");
    if (perturbs_p) out.line(r + " pw[" + std::to_string(f.np) + "];");
    for (int w = 0; w < nw; ++w) {
      if (!f.direction_used(w)) continue;
      const std::vector<bool> active = reached(w);
      out.comment("direction w = " + std::to_string(w));
      for (int c = 0; c < nx; ++c)
        out.line(element("xw", c) + " = " + element("x", c) +
                 (f.sens[c][w] ? " + " + eps + " * " + element("sens", c * nw + w) : "") + ";");
      const bool in_u = w >= nx && w < nx + nu, in_p = w >= nx + nu;
      for (int j = 0; in_u && j < nu; ++j)
        out.line(element("uw", j) + " = " + element("u", j) + (j == w - nx ? " + " + eps : "") + ";");
      for (int j = 0; in_p && j < f.np; ++j)
        out.line(element("pw", j) + " = " + element("p", j) + (j == w - nx - nu ? " + " + eps : "") + ";");
      for (int i = 0; i < nk; ++i)
        out.line(element("kw", i) + " = " + element("k_guess", i) +
                 (active[static_cast<std::size_t>(i % ny)] ? " + " + eps + " * " + element("dk", w * nk + i) : "") +
                 ";");
      for (int l = 0; l < ctx_.options.newton; ++l)
        out.line(ctx_.name("perturbed_iteration") + "(mem, xw, kw, t, " + (in_u ? "uw" : "u") + ", " +
                 (in_p ? "pw" : "p") + ");");
      for (int i = 0; i < nk; ++i)
        if (active[static_cast<std::size_t>(i % ny)])
          out.line(element("dk", w * nk + i) + " = (" + element("kw", i) + " - " + element("k", i) + ") / " + eps +
                   ";");
    }
    out.close();
    out.line("");
  }

  // dx_{n+1}/dw = dx_n/dw + h sum_i b_i dk_i/dw and, for Radau IIA DAEs,
  // dz_{n+1}/dw = dZ_s/dw (thesis eq. 4.4): statements for advance().
  void sensitivity_update(CodeWriter& out) const {
    const int nx = ctx_.nx(), s = ctx_.stages(), nk = ctx_.nk(), nw = ctx_.nw(), ny = ctx_.ny();
    const ModelFunctions& f = ctx_.fns;
    for (int rr = 0; rr < nx; ++rr)
      for (int w = 0; w < nw; ++w) {
        if (!f.sens[rr][w] || !ctx_.fns.direction_used(w)) continue;
        LinearCombination v(ctx_);
        for (int i = 0; i < s; ++i) v.add(ctx_.h * ctx_.tableau.b(i), element("mem->dk", w * nk + i * ny + rr));
        out.line(element("mem->sens", rr * nw + w) + " += " + v.str() + ";");
      }
    if (ctx_.nz() > 0 && ctx_.tableau.stiffly_accurate())
      for (int c = 0; c < ctx_.nz(); ++c)
        for (int w = 0; w < nw; ++w)
          if (f.sens[nx + c][w] && ctx_.fns.direction_used(w))
            out.line(element("mem->sens_z", c * nw + w) + " = " + element("mem->dk", w * nk + (s - 1) * ny + nx + c) + ";");
  }

  bool extrapolates() const { return ctx_.options.init == Init::Extrapolate && ctx_.stages() > 1; }

  void advance(CodeWriter& out) const {
    const int nx = ctx_.nx(), s = ctx_.stages(), ny = ctx_.ny(), nz = ctx_.nz();
    const std::string r = ctx_.pr.real();
    std::string doc = "x_{n+1} = x_n + h sum_i b_i k_i (thesis eq. 2.15)";
    if (ctx_.sensitivities()) doc += " and dx_{n+1}/dw = dx_n/dw + h sum_i b_i dk_i/dw";
    if (nz > 0)
      doc += ctx_.tableau.stiffly_accurate()
                 ? "; z_{n+1} = Z_s (stiffly accurate, thesis eq. 4.4)"
                 : "; z_{n+1} predicted by the polynomial through (t_n, z_n), (t_n + c_i h, Z_i) at t_{n+1} (thesis "
                   "eq. 4.10)";
    out.comment(doc + ".");
    out.line("static int " + ctx_.name("advance") + "(" + ctx_.name("memory") + "* mem)");
    out.open("");
    out.line(r + "* const x = mem->x;");
    out.line("const " + r + "* const k = mem->k;");
    emit_state_update(ctx_, "x", "k", out);
    if (ctx_.sensitivities()) sensitivity_update(out);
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

  // array[offset + i*NY + q] = sum_j D_ij k_old[j*NY + q].
  void extrapolate(int offset, const std::string& array, CodeWriter& out) const {
    const int s = ctx_.stages(), ny = ctx_.ny();
    for (int i = 0; i < s; ++i)
      for (int q = 0; q < ny; ++q) {
        LinearCombination v(ctx_);
        for (int j = 0; j < s; ++j) v.add(ctx_.tableau.extrapolation(i, j), element("k_old", j * ny + q));
        out.line(element(array, offset + i * ny + q) + " = " + v.str() + ";");
      }
  }

  void extrapolate_stages(CodeWriter& out) const {
    const int nk = ctx_.nk();
    const std::string r = ctx_.pr.real();
    out.comment(std::string("The next step's stages extrapolated from the collocation polynomial, K_i <- sum_j D_ij "
                            "K_j (thesis eq. 2.50-2.51)") +
                (uses_step_history() ? ", and so their derivatives dK/dw, the next guess of the sensitivity iterations."
                                     : "."));
    out.line("static void " + ctx_.name("extrapolate_stages") + "(" + ctx_.name("memory") + "* mem)");
    out.open("");
    out.line(r + "* const k = mem->k;");
    out.line(r + " k_old[" + std::to_string(nk) + "];");
    for (int i = 0; i < nk; ++i) out.line(element("k_old", i) + " = " + element("k", i) + ";");
    extrapolate(0, "k", out);
    if (uses_step_history())
      for (int w = 0; w < ctx_.nw(); ++w) {
        if (!ctx_.fns.direction_used(w)) continue;
        for (int i = 0; i < nk; ++i) out.line(element("k_old", i) + " = " + element("mem->dk", w * nk + i) + ";");
        extrapolate(w * nk, "mem->dk", out);
      }
    out.close();
    out.line("");
  }

  const EmitContext& ctx_;
  const NewtonStructure& newton_;
  std::vector<std::size_t> factorization_;  // per block: its factorisation function
  std::unique_ptr<AlgebraicSystem> algebraic_;  // DAEs only
};

}  // namespace

StepCode emit_irk(const EmitContext& ctx, const NewtonStructure& newton) { return IrkEmitter(ctx, newton).run(); }

}  // namespace irkgen::codegen
