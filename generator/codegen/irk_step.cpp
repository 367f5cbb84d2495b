// Collocation step with IFT-R sensitivities (thesis Alg. 2.4, 3.1.1, 4.1).
#include <algorithm>

#include "codegen/newton_blocks.h"
#include "codegen/steps.h"

namespace irkgen::codegen {
namespace {

class IrkEmitter {
 public:
  explicit IrkEmitter(const EmitContext& ctx) : ctx_(ctx), newton_(analyse_newton(ctx)) {}

  StepCode run() {
    StepCode code;
    const int nk = ctx_.nk();
    code.memory = {
        {"real", "x", ctx_.nx(), "state x_n at the start of the current step"},
        {"real", "k", nk, "stage derivatives k_i (thesis eq. 2.15): k[i*NX + r]"},
    };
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
                             "varying entries of df/d(x, u, p) at each stage: jac[i*" +
                                 std::to_string(ctx_.varying()) + " + slot]"});
    if (ctx_.sensitivities()) {
      code.memory.push_back({"real", "sens", ctx_.nx() * ctx_.nw(), "dx_n/dw, row-major: sens[r*NW + w]"});
      code.memory.push_back({"real", "dk", nk * ctx_.nw(), "dK/dw, column-major: dk[w*NK + i*NX + r]"});
    }
    emit_factorizations(code.functions);
    newton_matrix(code.functions);
    newton_solve(code.functions);
    newton_iteration(code.functions);
    if (ctx_.sensitivities()) sensitivities(code.functions);
    advance(code.functions);

    code.before_loop.comment(
        "First step only (thesis Alg. 4.1, lines 2-6): K = 0, factorise M there and take " +
        std::to_string(ctx_.options.newton_init) + " extra Newton iteration(s).");
    for (int i = 0; i < ctx_.nk(); ++i) code.before_loop.line(element("mem->k", i) + " = " + ctx_.lit(0) + ";");
    matrix_call(code.before_loop, "t0");
    for (int i = 0; i < ctx_.options.newton_init; ++i)
      code.before_loop.line(ctx_.name("newton_iteration") + "(mem, t0, u, p);");

    CodeWriter& body = code.loop_body;
    if (!ctx_.sensitivities()) {
      body.comment("Modified Newton (thesis Alg. 2.4): M at the initial guess of this step.");
      matrix_call(body, "t");
    }
    for (int i = 0; i < ctx_.options.newton; ++i) body.line(ctx_.name("newton_iteration") + "(mem, t, u, p);");
    if (ctx_.sensitivities()) {
      body.comment(
          "IFT-R (thesis 3.1.1): M at the converged stages gives this step's sensitivities and serves the next "
          "step's Newton iterations.");
      matrix_call(body, "t");
      body.line(ctx_.name("sensitivities") + "(mem);");
    }
    body.line("status = " + ctx_.name("advance") + "(mem);");
    body.line("if (status != " + ctx_.macro("STATUS_OK") + ") return status;");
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
    out.comment("Evaluates df/dw at the stages X_i = x_n + h sum_j a_ij k_j, assembles the diagonal blocks of "
                "M = I - h A (x) df/dx (thesis eq. 2.48) and factorises them.");
    out.line("static int " + ctx_.name("newton_matrix") + params());
    out.open("");
    out.line(r + " X[" + std::to_string(ctx_.nx()) + "];");
    if (newton_.rows > 0) out.line(r + "* const lu = mem->lu;");
    if (ctx_.varying() > 0) out.line(r + "* const jac = mem->jac;");
    if (newton_.rows > 0) out.line("int status;");
    for (int i = 0; i < s && ctx_.varying() > 0; ++i) {
      emit_stage_state(ctx_, i, "mem->x", "mem->k", out);
      out.line(ctx_.name("ode_jac") + "(" + stage_time(ctx_, i) + ", X, u, p, jac + " +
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
    const int s = ctx_.stages(), nx = ctx_.nx();
    SolveUses uses;
    for (const NewtonBlock& block : newton_.blocks) {
      if (!active[static_cast<std::size_t>(block.states.front())]) continue;
      for (int i = 0; i < s; ++i)
        for (int row : block.states) {
          LinearCombination v(ctx_);
          bool coupled = false;
          for (int j = 0; j < s; ++j)
            for (int c = 0; c < nx; ++c) {
              const OdeFunctions::Entry* e = ctx_.fns.entry(row, c);
              if (!e || !active[static_cast<std::size_t>(c)] || ctx_.tableau.a(i, j) == 0 ||
                  std::find(block.states.begin(), block.states.end(), c) != block.states.end())
                continue;
              coupled = true;
              uses.jac = uses.jac || !e->constant;
              v.add_jacobian(ctx_.h * ctx_.tableau.a(i, j), i * ctx_.varying(), row, c, element("b", j * nx + c));
            }
          if (coupled) out.line(element("b", i * nx + row) + " += " + v.str() + ";");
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
    const SolveUses uses = emit_solve(std::vector<bool>(static_cast<std::size_t>(ctx_.nx()), true), body);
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

  void newton_iteration(CodeWriter& out) const {
    const int nx = ctx_.nx(), s = ctx_.stages(), nk = ctx_.nk();
    const std::string r = ctx_.pr.real();
    out.comment("One modified Newton iteration on F(K) = 0, F_i = k_i - f(t_n + c_i h, X_i) (thesis eq. 2.46 and "
                "Alg. 2.4), with the factors of M already in memory.");
    out.line("static void " + ctx_.name("newton_iteration") + params());
    out.open("");
    out.line(r + " X[" + std::to_string(nx) + "];");
    out.line(r + " f[" + std::to_string(nx) + "];");
    out.line(r + " delta[" + std::to_string(nk) + "];");
    out.line(r + "* const k = mem->k;");
    for (int i = 0; i < s; ++i) {
      emit_stage_state(ctx_, i, "mem->x", "k", out);
      out.line(ctx_.name("ode") + "(" + stage_time(ctx_, i) + ", X, u, p, f);");
      for (int rr = 0; rr < nx; ++rr)
        out.line(element("delta", i * nx + rr) + " = " + element("k", i * nx + rr) + " - " + element("f", rr) + ";");
    }
    out.line(ctx_.name("newton_solve") + "(mem, delta);");
    for (int i = 0; i < nk; ++i) out.line(element("k", i) + " -= " + element("delta", i) + ";");
    out.close();
    out.line("");
  }

  // Whether the right-hand side for direction w (and so dK/dw) is structurally nonzero.
  bool direction_used(int w) const {
    for (const OdeFunctions::Entry& e : ctx_.fns.jac)
      if (e.col < ctx_.nx() ? ctx_.fns.sens[e.col][w] : e.col == w) return true;
    return false;
  }

  void sensitivities(CodeWriter& out) const {
    const int nx = ctx_.nx(), s = ctx_.stages(), nk = ctx_.nk(), nw = ctx_.nw();
    const std::string r = ctx_.pr.real();
    out.comment("IFT sensitivities (thesis eq. 3.7): solve M dK/dw = blkdiag(df/dx_i) dx_n/dw + [0 df/du_i "
                "df/dp_i], then dx_{n+1}/dw = dx_n/dw + h sum_i b_i dk_i/dw.");
    out.line("static void " + ctx_.name("sensitivities") + "(" + ctx_.name("memory") + "* mem)");
    out.open("");
    bool any_direction = false;
    for (int w = 0; w < nw; ++w) any_direction = any_direction || direction_used(w);
    if (!any_direction) {
      out.line("(void)mem;  /* f depends on no state, control or parameter: dx/dw stays [I 0 0] */");
      out.close();
      out.line("");
      return;
    }
    out.line(r + "* const sens = mem->sens;");
    out.line(r + "* const dk = mem->dk;");
    if (ctx_.varying() > 0) out.line("const " + r + "* const jac = mem->jac;");
    for (int w = 0; w < nw; ++w) {
      if (!direction_used(w)) continue;
      for (int i = 0; i < s; ++i)
        for (int rr = 0; rr < nx; ++rr) {
          if (!ctx_.fns.sens[rr][w]) continue;  // structurally zero, and never read
          LinearCombination v(ctx_);
          for (int c = 0; c < nx; ++c)
            if (ctx_.fns.sens[c][w]) v.add_jacobian(1, i * ctx_.varying(), rr, c, element("sens", c * nw + w));
          if (w >= nx) v.add_jacobian(1, i * ctx_.varying(), rr, w);
          out.line(element("dk", w * nk + i * nx + rr) + " = " + v.str() + ";");
        }
    }
    // One solve per direction, specialised to the states that direction reaches.
    for (int w = 0; w < nw; ++w) {
      if (!direction_used(w)) continue;
      std::vector<bool> active(static_cast<std::size_t>(nx));
      for (int rr = 0; rr < nx; ++rr) active[static_cast<std::size_t>(rr)] = ctx_.fns.sens[rr][w];
      CodeWriter solve;
      SolveUses uses = emit_solve(active, solve);
      uses.jac = false;  // declared for the whole function above
      out.open("");
      out.comment("direction w = " + std::to_string(w));
      out.line(r + "* const b = dk + " + std::to_string(w * nk) + ";");
      declare_factors(uses, out);
      out.block(solve.str());
      out.close();
    }
    for (int rr = 0; rr < nx; ++rr)
      for (int w = 0; w < nw; ++w) {
        if (!ctx_.fns.sens[rr][w] || !direction_used(w)) continue;
        LinearCombination v(ctx_);
        for (int i = 0; i < s; ++i) v.add(ctx_.h * ctx_.tableau.b(i), element("dk", w * nk + i * nx + rr));
        out.line(element("sens", rr * nw + w) + " += " + v.str() + ";");
      }
    out.close();
    out.line("");
  }

  void advance(CodeWriter& out) const {
    const int nx = ctx_.nx(), s = ctx_.stages(), nk = ctx_.nk();
    const std::string r = ctx_.pr.real();
    const bool extrapolate = ctx_.options.init == Init::Extrapolate && s > 1;
    out.comment(std::string("x_{n+1} = x_n + h sum_i b_i k_i (thesis eq. 2.15); ") +
                (extrapolate ? "next step's stages extrapolated from the collocation polynomial, k_i <- sum_j "
                               "D_ij k_j (thesis eq. 2.50-2.51)."
                             : "the next step starts from these stages (warm start, thesis 2.5.2)."));
    out.line("static int " + ctx_.name("advance") + "(" + ctx_.name("memory") + "* mem)");
    out.open("");
    out.line(r + "* const x = mem->x;");
    out.line(r + "* const k = mem->k;");
    if (extrapolate) {
      out.line(r + " k_old[" + std::to_string(nk) + "];");
      for (int i = 0; i < nk; ++i) out.line(element("k_old", i) + " = " + element("k", i) + ";");
    }
    emit_state_update(ctx_, "x", "k", out);
    if (extrapolate)
      for (int i = 0; i < s; ++i)
        for (int rr = 0; rr < nx; ++rr) {
          LinearCombination v(ctx_);
          for (int j = 0; j < s; ++j) v.add(ctx_.tableau.extrapolation(i, j), element("k_old", j * nx + rr));
          out.line(element("k", i * nx + rr) + " = " + v.str() + ";");
        }
    emit_finite_check(ctx_, "x", nx, out);
    out.line("return " + ctx_.macro("STATUS_OK") + ";");
    out.close();
    out.line("");
  }

  const EmitContext& ctx_;
  NewtonStructure newton_;
  std::vector<std::size_t> factorization_;  // per block: its factorisation function
};

}  // namespace

StepCode emit_irk(const EmitContext& ctx) { return IrkEmitter(ctx).run(); }

}  // namespace irkgen::codegen
