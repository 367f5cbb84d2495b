// What the user asked the generator for (the CLI options).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "codegen/print/c_printer.h"

namespace irkgen::codegen {

enum class Init { Extrapolate, Warm };
// The first step's guess of the stage derivatives: zero (thesis 2.5.1), or
// the right-hand side at the start, k_i = f(t0, x0[, z0], u) for the
// explicit rows (an explicit Euler predictor; the implicit rows start at 0).
enum class FirstGuess { Zero, Rhs };
// How the Newton matrix is factorised: LU with partial pivoting (thesis Alg.
// 2.2) or Householder QR (thesis 2.4.2, C.2).
enum class LinearSolver { Lu, Qr };
// Whether rows linear in their own unknowns with constant coefficients (the
// kinematic rows der(q) = v) are eliminated from the run-time blocks of the
// Newton matrix at generation time (codegen/linalg/newton_blocks.h), or every
// block is factorised whole, as before the elimination existed.
enum class Structure { Eliminate, None };
// Forward sensitivities of the collocation stages (thesis chapter 3): IFT with
// reuse of the factorised Jacobian (3.1.1), IFT with a second factorisation
// per step (3.1), IND by AD (3.2.2, eq. 3.12) and IND by finite differences
// (3.2.1), or none; or the discrete adjoint lambda^T dx(T)/dw of a seed
// lambda (thesis 3.4, codegen/adjoint/adjoint_sweep.h), whose forward pass
// iterates as IFT-R's does and keeps what the sweep reads.
enum class Sensitivities { IftR, Ift, IndAd, Fd, None, Adjoint };

// Every value of Sensitivities as --sens spells it, in the enum's order.
const std::vector<const char*>& sensitivity_names();

// --output NAME:N (N equidistant points t0 + j T/N, j = 1..N) or
// --output NAME:t1,t2,... (increasing times after t0, in (0, T]).
struct OutputRequest {
  std::string group;
  int count = 0;                   // equidistant grid, or 0
  std::vector<long double> times;  // given times when count is 0
  std::string spec() const;        // the argument as --output takes it
};

// Letters, digits and '_', not starting with a digit.
bool is_identifier(const std::string& s);

// Points of one group, at most: the tables and y arrays grow with them.
constexpr unsigned long kMaxOutputPoints = 1000000;

// Parses the argument of --output; throws std::invalid_argument with a
// message naming the argument.
OutputRequest parse_output_request(const std::string& text);

struct Options {
  std::string method = "gl4";
  long double horizon = 0.1L;
  int steps = 1;
  int newton = 2;       // Newton iterations per step
  int newton_init = 1;  // extra iterations in a call's first step
  // A step whose iterations have not converged (newton_tol) refactorises M
  // at its current iterate and iterates again, at most this many times.
  int newton_recover = 8;
  long double newton_tol = 0;  // bound of the remaining Newton error; 0: the precision's default
  bool error_estimate = false;  // a local error estimate per step, its sum in mem->error_estimate
  long double atol = 1e-6L, rtol = 1e-3L;  // its scale atol + rtol |x|
  int alg_newton = 1;   // DAEs: Newton iterations on g(t_{n+1}, x_{n+1}, z) = 0 per step (thesis eq. 4.3d)
  int alg_init = 5;     // DAEs: Newton iterations making z0 consistent before the first step
  Init init = Init::Extrapolate;
  FirstGuess first_guess = FirstGuess::Zero;
  Sensitivities sens = Sensitivities::IftR;
  // --hessian: also mem->hess = lambda^T d^2 (x(T), z(T))/dw^2 (adjoint/hessian.h);
  // it needs the forward sensitivities, so it takes --sens ift-r or adjoint
  // and the integrator is the same for both.
  bool hessian = false;
  LinearSolver linear_solver = LinearSolver::Lu;
  Structure structure = Structure::Eliminate;
  Precision precision = Precision::Double;
  std::string prefix;   // empty: the model name followed by '_'
  bool emit_driver = false;
  // Generated into another integrator's files (the --error-estimate
  // companion): the source omits its file comment and its #include.
  bool embedded = false;
  bool profile = false;  // calls P_profile_enter/leave around factorisations, solves and Jacobians
  // For measuring the worst case (docs/TARGETS.md): every convergence test of
  // an implicit method fails but the last recovery's, and every recovery and
  // consistency iteration runs, so that each call takes the path the header's
  // WORST_ bounds are for. The results are those of more iterations.
  bool worst_path = false;
  std::vector<OutputRequest> outputs;  // continuous output groups, in command-line order
  std::map<std::string, long double> consts;  // --const NAME=VALUE: the model's consts replaced
  long max_unknowns = 60;    // unknowns of the largest run-time Newton block above which generation refuses
  long max_code_kb = 2048;   // estimated source size above which generation refuses
  // Longest unrolled function (lines) before it is split (codegen/print/function_split.h);
  // the default is the knee measured in docs/ROBUSTNESS.md.
  int max_function_lines = 600;

  // Every option that shapes the code, as a command line, recorded in the
  // generated header (the size limits only decide whether it is generated).
  std::string describe() const;
  std::string output_options() const;  // the --output part of describe()
};

const char* to_string(Init init);
const char* to_string(Sensitivities sens);
const char* to_string(LinearSolver solver);
const char* to_string(Structure structure);
const char* to_string(Precision precision);

}  // namespace irkgen::codegen
