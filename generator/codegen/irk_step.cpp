// Collocation step with IFT-R sensitivities (thesis Alg. 2.4, 3.1.1, 4.1).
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
                             "LU factors of the diagonal blocks of M = dF/dK, block-triangular over " +
                                 newton_.describe(ctx_.model) +
                                 " ({} factorised here, () at generation time, [] identity)"});
      code.memory.push_back({"int", "lu_perm", newton_.rows, "row permutations: K index of each factor row"});
      code.memory.push_back({"real", "lu_dinv", newton_.rows, "reciprocals of the diagonals of U"});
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
    if (algebraic_) algebraic_->add_memory(code.memory);
    emit_factorizations(code.functions);
    newton_matrix(code.functions);
    newton_solve(code.functions);
    newton_iteration(code.functions);
    if (ctx_.sensitivities()) sensitivities(code.functions);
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

    CodeWriter& body = code.solve;
    if (!ctx_.sensitivities()) {
      body.comment("Modified Newton (thesis Alg. 2.4): M at the initial guess of this step.");
      matrix_call(body, "t");
    }
    newton_iterations(body);
    if (ctx_.sensitivities()) {
      body.comment(
          "IFT-R (thesis 3.1.1): M at the converged stages gives this step's sensitivities and serves the next "
          "step's Newton iterations.");
      matrix_call(body, "t");
      body.line(ctx_.name("sensitivities") + "(mem);");
    }
    code.advance.line("status = " + ctx_.name("advance") + "(mem);");
    code.advance.line("if (status != " + ctx_.macro("STATUS_OK") + ") return status;");
    if (algebraic_) algebraic_->emit_end_point(code.advance);
    if (extrapolates()) code.next.line(ctx_.name("extrapolate_stages") + "(mem);");
    return code;
  }

 private:
  // One factorisation function per distinct block structure.
  void emit_factorizations(CodeWriter& out) {
    std::vector<std::size_t> firsts;  // first block of each distinct structure
    factorization_.assign(newton_.blocks.size(), 0);
    for (std::size_t b = 0; b < newton_.blocks.size(); ++b) {
      if (!newton_.blocks[b].runtime()) continue;
      std::size_t f = 0;
      while (f < firsts.size() && !same_structure(newton_.blocks[firsts[f]].plan, newton_.blocks[b].plan)) ++f;
      if (f == firsts.size()) firsts.push_back(b);
      factorization_[b] = f;
    }
    for (std::size_t f = 0; f < firsts.size(); ++f) {
      std::string users;
      for (std::size_t b = 0; b < newton_.blocks.size(); ++b)
        if (newton_.blocks[b].runtime() && factorization_[b] == f)
          users += std::string(users.empty() ? "" : ", ") + "the block of " + block_name(ctx_.model, newton_.blocks[b]);
      emit_lu_factorize(newton_.blocks[firsts[f]].plan, ctx_.pr, factorize_name(f), users, out);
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
    body.comment("Divergence check: the last correction is not smaller than the one before.");
    body.open("if (newton_last > " + ctx_.macro("NEWTON_TOL") + " && newton_last >= newton_previous)");
    body.line("return " + ctx_.macro("STATUS_NEWTON") + ";");
    body.close();
  }

  std::string factorize_name(std::size_t f) const { return ctx_.name("lu_factorize_" + std::to_string(f)); }

  void matrix_call(CodeWriter& out, const std::string& t) const {
    out.line("status = " + ctx_.name("newton_matrix") + "(mem, " + t + ", u, p);");
    out.line("if (status != " + ctx_.macro("STATUS_OK") + ") return status;");
  }

  std::string params() const {
    const std::string r = ctx_.pr.real();
    return "(" + ctx_.name("memory") + "* mem, " + r + " t, const " + r + "* u, const " + r + "* p)";
  }

  void newton_matrix(CodeWriter& out) const {
    const int s = ctx_.stages();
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
    for (int i = 0; i < s && ctx_.varying() > 0; ++i) {
      emit_stage_state(ctx_, i, "mem->x", "mem->k", out);
      out.line(jacobian_function(ctx_.fns, ctx_.pr) + "(" + stage_arguments(i, "mem->k") + ", jac + " +
               std::to_string(i * ctx_.varying()) + ");");
    }
    if (ctx_.varying() == 0) out.line("(void)X; (void)t; (void)u; (void)p;");
    if (ctx_.varying() == 0 && newton_.rows == 0) out.line("(void)mem;  /* M is constant: factorised at generation time */");
    for (std::size_t b = 0; b < newton_.blocks.size(); ++b) {
      const NewtonBlock& block = newton_.blocks[b];
      if (!block.runtime()) continue;
      const int m = block.plan.m;
      for (int row = 0; row < m; ++row)
        for (int col = 0; col < m; ++col)
          if (block.plan.fill[row][col])
            out.line(element("lu", block.lu_offset + row * m + col) + " = " + newton_entry(ctx_, block, row, col) + ";");
      for (int i = 0; i < m; ++i)
        out.line(element("mem->lu_perm", block.row_offset + i) + " = " + std::to_string(block.unknowns[i]) + ";");
      out.line("status = " + factorize_name(factorization_[b]) + "(lu + " + std::to_string(block.lu_offset) +
               ", mem->lu_perm + " + std::to_string(block.row_offset) + ", mem->lu_dinv + " +
               std::to_string(block.row_offset) + ");");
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
      out.line("const int* const perm = mem->lu_perm;");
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
    out.block(body.str());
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
    const int nx = ctx_.nx(), s = ctx_.stages(), nk = ctx_.nk(), ny = ctx_.ny();
    const bool checked = ctx_.newton_check();
    const std::string r = ctx_.pr.real();
    out.comment(std::string(ctx_.fns.ode_form
                                ? "One modified Newton iteration on F(K) = 0, F_i = k_i - f(t_n + c_i h, X_i) (thesis "
                                  "eq. 2.46 and Alg. 2.4), with the factors of M already in memory."
                                : "One modified Newton iteration on F(K) = 0, rows F_i = (f(t_n + c_i h, k_i, X_i, Z_i), "
                                  "g(t_n + c_i h, X_i, Z_i)) (thesis eq. 4.3a-b and Alg. 2.4; explicit rows as k_i - f), "
                                  "with the factors of M already in memory.") +
                (checked ? " Returns the correction's squared size q = |delta|^2 / (1 + |K|^2)." : ""));
    out.line("static " + (checked ? r : std::string("void")) + " " + ctx_.name("newton_iteration") + params());
    out.open("");
    out.line(r + " X[" + std::to_string(nx) + "];");
    out.line(r + " f[" + std::to_string(ny) + "];");
    out.line(r + " delta[" + std::to_string(nk) + "];");
    if (checked) out.line(r + " correction = " + ctx_.lit(0) + ", size = " + ctx_.lit(0) + ";");
    out.line(r + "* const k = mem->k;");
    for (int i = 0; i < s; ++i) {
      emit_stage_state(ctx_, i, "mem->x", "k", out);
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
    out.comment("IFT sensitivities of the stages (thesis eq. 3.7, 4.17): solve M dK/dw = -dF/dx_n dx_n/dw - "
                "dF/d(u, p); advance() takes them to the step's end.");
    out.line("static void " + ctx_.name("sensitivities") + "(" + ctx_.name("memory") + "* mem)");
    out.open("");
    bool any_direction = false;
    for (int w = 0; w < nw; ++w) any_direction = any_direction || ctx_.fns.direction_used(w);
    if (!any_direction) {
      out.line("(void)mem;  /* the model depends on no state, control or parameter: dx/dw stays [I 0 0] */");
      out.close();
      out.line("");
      return;
    }
    out.line("const " + r + "* const sens = mem->sens;");
    out.line(r + "* const dk = mem->dk;");
    // The right-hand sides read the varying entries of dF/d(x, u, p), the
    // solves' couplings maybe those of dF/d(xdot, z) too.
    bool reads_jac = false;
    for (const ModelFunctions::Entry& e : f.jac) reads_jac = reads_jac || (!e.constant && e.col < nw);
    CodeWriter solves;
    for (int w = 0; w < nw; ++w) {
      if (!ctx_.fns.direction_used(w)) continue;
      std::vector<bool> active(static_cast<std::size_t>(ny));
      for (int q = 0; q < ny; ++q) active[static_cast<std::size_t>(q)] = f.sens[q][w];
      CodeWriter solve;
      SolveUses uses = emit_solve(active, solve);
      reads_jac = reads_jac || uses.jac;
      uses.jac = false;  // declared for the whole function
      solves.open("");
      solves.comment("direction w = " + std::to_string(w));
      solves.line(r + "* const b = dk + " + std::to_string(w * nk) + ";");
      declare_factors(uses, solves);
      solves.block(solve.str());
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

  void extrapolate_stages(CodeWriter& out) const {
    const int s = ctx_.stages(), nk = ctx_.nk(), ny = ctx_.ny();
    const std::string r = ctx_.pr.real();
    out.comment("The next step's stages extrapolated from the collocation polynomial, K_i <- sum_j D_ij K_j "
                "(thesis eq. 2.50-2.51).");
    out.line("static void " + ctx_.name("extrapolate_stages") + "(" + ctx_.name("memory") + "* mem)");
    out.open("");
    out.line(r + "* const k = mem->k;");
    out.line(r + " k_old[" + std::to_string(nk) + "];");
    for (int i = 0; i < nk; ++i) out.line(element("k_old", i) + " = " + element("k", i) + ";");
    for (int i = 0; i < s; ++i)
      for (int q = 0; q < ny; ++q) {
        LinearCombination v(ctx_);
        for (int j = 0; j < s; ++j) v.add(ctx_.tableau.extrapolation(i, j), element("k_old", j * ny + q));
        out.line(element("k", i * ny + q) + " = " + v.str() + ";");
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
