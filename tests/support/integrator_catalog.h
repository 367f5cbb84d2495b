// Every integrator the test build generated, reachable by name with a
// double-precision interface whatever its own real type.
#pragma once

#include <string>
#include <vector>

#include "dae_reference.h"
#include "reference.h"

namespace irkgen_test {

// What the memory struct reports after a call; -1 where the integrator has
// no such member (explicit methods or --newton 1; no --error-estimate).
struct Diagnostics {
  long iterations = -1;  // mem->newton_iterations
  long recovered = -1;   // mem->newton_recovered
  double theta2 = -1;    // mem->newton_theta2_max
  double estimate = -1;  // mem->error_estimate
};

struct GeneratedIntegrator {
  const char* name;    // CMake name, e.g. "crane_gl4_n3"
  const char* model;   // model file stem, e.g. "crane"
  const char* method;  // --method
  int steps;
  int single;          // 1: --precision single
  int sensitivities;   // 0: --sens none
  int nx, nz, nu, np;
  double horizon;
  // One call of <prefix>integrate on fresh memory; dx may be null without
  // sensitivities. Inputs and outputs are converted from/to double.
  // Explicit ODEs only (null otherwise):
  int (*integrate)(double t0, const double* x0, const double* u, const double* p, double* x, double* dx);
  void (*rhs)(double t, const double* x, const double* u, const double* p, double* f);
  void (*rhs_jacobian)(double t, const double* x, const double* u, const double* p, double* jac);
  // Every model; z0, z and dz are ignored when nz is 0:
  int (*integrate_dae)(double t0, const double* x0, const double* z0, const double* u, const double* p, double* x,
                       double* dx, double* z, double* dz);
  // DAE-form models (algebraic states or implicit equations; null otherwise):
  void (*residual)(double t, const double* xdot, const double* x, const double* z, const double* u, const double* p,
                   double* res);
  void (*residual_jacobian)(double t, const double* xdot, const double* x, const double* z, const double* u,
                            const double* p, double* jac);

  // The output group generated with --output ("" and 0 points if none):
  // y[j*output_ny + i] and dy[(j*output_ny + i)*nw + w] as the header documents.
  const char* output_group;
  int output_points, output_ny;
  int (*integrate_output)(double t0, const double* x0, const double* z0, const double* u, const double* p, double* x,
                          double* dx, double* z, double* dz, double* y, double* dy);
  // The group's values at given (t, xdot, x, z, u, p) (null without a group).
  void (*output)(double t, const double* xdot, const double* x, const double* z, const double* u, const double* p,
                 double* y);
  // Of the last call on this integrator.
  Diagnostics (*diagnostics)();
  // --sens adjoint (null otherwise): one call with the seed lambda[nx + nz +
  // output_points*output_ny]; x[nx] and z[nz] the end state, adj[nw] =
  // lambda^T d(x, z, y)/dw.
  int (*integrate_adjoint)(double t0, const double* x0, const double* z0, const double* u, const double* p,
                           const double* lambda, double* x, double* z, double* adj);
  // --hessian (null otherwise): the same, and hess[nw*(nw+1)/2] = lambda^T
  // d^2(x, z)/dw^2, row by row of the lower triangle.
  int (*integrate_hessian)(double t0, const double* x0, const double* z0, const double* u, const double* p,
                           const double* lambda, double* x, double* z, double* adj, double* hess);

  int nw() const { return nx + nu + np; }
  // The model as a problem for cvodes_solve (explicit ODEs) or idas_solve.
  OdeProblem problem() const;
  DaeProblem dae_problem() const;
};

const std::vector<const GeneratedIntegrator*>& all_integrators();
// Throws std::out_of_range naming the missing integrator.
const GeneratedIntegrator& integrator(const std::string& name);

}  // namespace irkgen_test
