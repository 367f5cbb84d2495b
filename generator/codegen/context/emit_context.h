// Everything the integrator emitters share: the model, its derivative
// structure, the method, the options and the printer.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "codegen/context/options.h"
#include "codegen/model_code/model_functions.h"
#include "codegen/print/c_printer.h"
#include "methods/tableau.h"
#include "model/model.h"

namespace irkgen::codegen {

struct EmitContext {
  const model::Model& model;
  const ModelFunctions& fns;
  const methods::Tableau& tableau;
  const Options& options;
  const CPrinter& pr;
  long double h;  // step size, known at generation time
  // The continuous output reads z: dz_0/dw of the consistent z0 is needed.
  bool z0_sensitivities = false;

  int nx() const { return fns.nx; }
  int nz() const { return fns.nz; }
  int ny() const { return fns.ny(); }  // stage unknowns per stage: k_i, then Z_i
  int nw() const { return fns.nw(); }
  int stages() const { return tableau.stages(); }
  int nk() const { return stages() * ny(); }
  int varying() const { return fns.varying; }  // computed df/dw entries per stage
  // Forward sensitivities dx/dw (the schemes but none and adjoint).
  bool sensitivities() const { return options.sens != Sensitivities::None && options.sens != Sensitivities::Adjoint; }
  // The backward sweep: --sens adjoint, whose forward pass has no
  // sensitivities, or --hessian, whose forward pass is IFT-R's.
  bool adjoint() const { return options.sens == Sensitivities::Adjoint || options.hessian; }
  bool hessian() const { return options.hessian; }
  int hessian_size() const { return nw() * (nw() + 1) / 2; }  // its packed lower triangle
  // Whether an implicit step factorises M at its converged stages after its
  // iterations, which then serves the next step's Newton iterations: IFT-R,
  // whose sensitivities solve with it, and the adjoint, whose sweep keeps it.
  // The other schemes factorise M at each step's initial guess.
  bool factorises_converged_stages() const {
    return options.sens == Sensitivities::IftR || adjoint();
  }
  // Above kUnrolledEntries entries in dx/dw (NX x NW), the sensitivity arrays
  // are started, advanced, checked and stored by loops, and directions that
  // share their statements are solved in one loop (irk_sensitivities.h,
  // direction_groups): unrolled, they are most of a large model's code
  // (chain of 5 masses: 24 directions, 190 of 345 KB). Below, the unrolled
  // statements are as short as the loops and skip their counters.
  static constexpr int kUnrolledEntries = 100;
  bool loops_over_directions() const { return nx() * nw() > kUnrolledEntries; }
  // IFT and IFT-R advance dx/dw right after each direction's solve, which
  // leaves dK/dw in registers, instead of in advance(); the continuous
  // output reads dx_n/dw between the two, so with outputs advance() does it,
  // and with --hessian, which keeps dK/dw.
  bool advances_sensitivities_in_solve() const {
    return (options.sens == Sensitivities::Ift || options.sens == Sensitivities::IftR) && options.outputs.empty() &&
           !options.hessian;
  }
  // --error-estimate sums the embedded pair's local estimates instead of
  // running a companion integration (outputs/error_estimate.h).
  bool estimates_by_embedded_pair() const { return options.error_estimate && tableau.has_embedded_pair(); }
  // Implicit methods with two or more Newton iterations check them for divergence.
  bool newton_check() const { return !tableau.is_explicit() && options.newton > 1; }
  // The real type's machine epsilon, and its square root: the tolerance of
  // the convergence checks and the finite-difference perturbation.
  long double epsilon() const {
    return pr.precision() == Precision::Single ? std::numeric_limits<float>::epsilon()
                                               : std::numeric_limits<double>::epsilon();
  }
  long double sqrt_epsilon() const { return std::sqrt(epsilon()); }
  long double fd_perturbation() const { return std::ldexp(1.0L, static_cast<int>(std::lround(std::log2(sqrt_epsilon())))); }
  std::string lit(long double v) const { return pr.literal(v); }
  std::string macro(const std::string& base) const { return pr.macro(base); }
  std::string name(const std::string& base) const { return pr.name(base); }
};

// The phases a --profile build reports (thesis Table 6.2); everything else
// is "the rest", the call's total minus these.
enum class Phase { Factorization, Solve, Jacobian };
constexpr int kPhases = 3;
const char* phase_macro(Phase phase);  // "PHASE_LU", "PHASE_SOLVE", "PHASE_JACOBIAN"

// With --profile, P_profile_enter(phase) and P_profile_leave(phase) lines
// around what `emit` writes to out; without, just what it writes.
template <class Emit>
void profiled(const EmitContext& ctx, Phase phase, CodeWriter& out, Emit&& emit) {
  if (ctx.options.profile) out.line(ctx.name("profile_enter") + "(" + ctx.macro(phase_macro(phase)) + ");");
  emit();
  if (ctx.options.profile) out.line(ctx.name("profile_leave") + "(" + ctx.macro(phase_macro(phase)) + ");");
}

// A linear combination "c1*v1 + c2*v2 + ... + c0" of C terms with constant
// coefficients; zero coefficients are dropped, unit ones printed bare, and
// terms of one coefficient share its multiplication: c*(v1 + v2) (the
// Gauss weights b_i, and h a_ij times the Jacobian entries of a row).
class LinearCombination {
 public:
  // Computed Jacobian entries are read from the array named `jac`.
  explicit LinearCombination(const EmitContext& ctx, std::string jac = "jac") : ctx_(ctx), jac_(std::move(jac)) {}
  LinearCombination& add(const std::string& term) { return add(1, term); }
  LinearCombination& add(long double coefficient, const std::string& term);
  LinearCombination& add_constant(long double value) {
    constant_ += value;
    return *this;
  }
  // += coefficient * (df_row/dw_col) [* factor], where the entry's computed
  // value is at <jac>[offset + slot]; constant entries are folded in.
  LinearCombination& add_jacobian(long double coefficient, int offset, int row, int col,
                                  const std::string& factor = "");
  std::string str() const;  // "0" when empty

 private:
  const EmitContext& ctx_;
  std::string jac_;
  struct Group {
    bool negative;
    std::string factor;  // the printed magnitude, "" for 1 (a unit coefficient is never grouped)
    std::vector<std::string> terms;
  };
  std::vector<Group> groups_;  // in the order of their first term
  long double constant_ = 0;
};

// Lines x[r] = x[r] + h sum_i b_i k_i[r] (thesis eq. 2.15), in place; k
// holds the stage unknowns k[i*NY + r].
void emit_state_update(const EmitContext& ctx, const std::string& x, const std::string& k, CodeWriter& out);

// "t + c*h" for stage i: the stage time as a C expression.
std::string stage_time(const EmitContext& ctx, int stage);

// Lines X[r] = x[r] + h sum_j a_ij k_j[r] (thesis eq. 2.20).
void emit_stage_state(const EmitContext& ctx, int stage, const std::string& x, const std::string& k,
                      CodeWriter& out);

// A line returning STATUS_NONFINITE unless every array[i] is finite
// (CPrinter::nonfinite_condition: safe under fast-math flags); a loop
// above kUnrolledEntries, in a block declaring its counter i unless the
// caller has one (declares_counter false).
void emit_finite_check(const EmitContext& ctx, const std::string& array, int count, CodeWriter& out,
                       bool declares_counter = true);
// The same over C expressions, returning STATUS_<status>.
void emit_finite_check(const EmitContext& ctx, const std::vector<std::string>& values, const std::string& status,
                       CodeWriter& out);

}  // namespace irkgen::codegen
