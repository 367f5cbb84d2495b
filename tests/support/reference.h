// CVODES reference solutions (BDF, dense direct solver, forward sensitivities)
// for ODE models, with the model functions taken from irkgen's own public
// rhs/rhs_jacobian so the reference integrates exactly the model the
// generated integrators do.
#pragma once

#include <functional>
#include <vector>

namespace irkgen_test {

struct OdeProblem {
  int nx = 0, nu = 0, np = 0;
  std::function<void(double t, const double* x, const double* u, const double* p, double* f)> rhs;
  // Dense df/d(x, u, p), row-major nx x (nx + nu + np).
  std::function<void(double t, const double* x, const double* u, const double* p, double* jac)> jacobian;
  int nw() const { return nx + nu + np; }
};

struct ReferenceOptions {
  double rtol = 1e-12;
  double atol = 1e-12;
  bool sensitivities = true;
  bool sensitivity_error_control = true;  // include dx in the local error test
  bool staggered = false;                 // staggered corrector for the sensitivities, else simultaneous
  long max_steps = 1000000;
};

struct ReferenceResult {
  std::vector<double> x;   // x(t0 + horizon)
  std::vector<double> dx;  // row-major nx x nw, when sensitivities were asked for
  long steps = 0;
};

// A CVODES solver set up once and reinitialised for every solve, as a
// real-time user of CVODES would run it (what the benchmarks time).
class CvodesSolver {
 public:
  CvodesSolver(const OdeProblem& problem, const ReferenceOptions& options);
  ~CvodesSolver();
  CvodesSolver(const CvodesSolver&) = delete;
  CvodesSolver& operator=(const CvodesSolver&) = delete;

  // Throws std::runtime_error when CVODES reports a failure.
  ReferenceResult solve(double t0, double horizon, const std::vector<double>& x0, const std::vector<double>& u,
                        const std::vector<double>& p);

 private:
  struct State;
  State* state_;
};

// One solve with a fresh solver.
ReferenceResult cvodes_solve(const OdeProblem& problem, double t0, double horizon, const std::vector<double>& x0,
                             const std::vector<double>& u, const std::vector<double>& p,
                             const ReferenceOptions& options = {});

// The thesis's error measure (chapter 6): max over i of |x_i - ref_i| / |ref_i|.
double max_relative_error(const std::vector<double>& x, const std::vector<double>& ref);

}  // namespace irkgen_test
