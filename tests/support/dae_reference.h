// IDAS reference solutions (variable-order BDF, dense direct solver, forward
// sensitivities) for DAE models, with the model functions taken from
// irkgen's own public residual/residual_jacobian.
#pragma once

#include <functional>
#include <vector>

#include "reference.h"

namespace irkgen_test {

struct DaeProblem {
  int nx = 0, nz = 0, nu = 0, np = 0;
  // res = lhs - rhs of the NX + NZ equations.
  std::function<void(double t, const double* xdot, const double* x, const double* z, const double* u, const double* p,
                     double* res)>
      residual;
  // Dense d res/d(xdot, x, z, u, p), row-major (nx + nz) x nv().
  std::function<void(double t, const double* xdot, const double* x, const double* z, const double* u, const double* p,
                     double* jac)>
      jacobian;
  int nw() const { return nx + nu + np; }
  int nv() const { return 2 * nx + nz + nu + np; }
};

struct DaeReferenceResult {
  std::vector<double> x, z;  // at t0 + horizon
  std::vector<double> xdot;  // der(x) there
  std::vector<double> dx;    // row-major nx x nw, when sensitivities were asked for
  std::vector<double> dz;    // row-major nz x nw
  long steps = 0;
};

// An IDAS solver set up once and reinitialised for every solve. Each solve
// first makes z0 (and the sensitivities' algebraic parts) consistent with
// x0 (IDACalcIC), as irkgen's integrators do.
class IdasSolver {
 public:
  IdasSolver(const DaeProblem& problem, const ReferenceOptions& options);
  ~IdasSolver();
  IdasSolver(const IdasSolver&) = delete;
  IdasSolver& operator=(const IdasSolver&) = delete;

  // Throws std::runtime_error when IDAS reports a failure.
  DaeReferenceResult solve(double t0, double horizon, const std::vector<double>& x0, const std::vector<double>& z0,
                           const std::vector<double>& u, const std::vector<double>& p);
  // The solution at increasing times after t0 from one integration (IDAS
  // interpolates between its steps, within the tolerances).
  std::vector<DaeReferenceResult> solve_at(double t0, const std::vector<double>& times, const std::vector<double>& x0,
                                           const std::vector<double>& z0, const std::vector<double>& u,
                                           const std::vector<double>& p);

 private:
  struct State;
  State* state_;
};

DaeReferenceResult idas_solve(const DaeProblem& problem, double t0, double horizon, const std::vector<double>& x0,
                              const std::vector<double>& z0, const std::vector<double>& u,
                              const std::vector<double>& p, const ReferenceOptions& options = {});

}  // namespace irkgen_test
