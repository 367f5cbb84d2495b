// The continuous adjoint by CVODES' adjoint module (CVODEA): the forward
// problem with checkpoints, then the backward problem
//   dlambda/dt = -df/dx^T lambda,  dmu/dt = -df/d(u,p)^T lambda,
// from (lambda, mu)(T) = (seed, 0) to t0, where (lambda, mu)(t0) =
// seed^T dx(T)/d(x0, u, p). (u and p enter as states whose derivative is 0,
// so mu is the backward problem's own state, not a quadrature.)
#pragma once

#include <vector>

#include "reference.h"

namespace irkgen_test {

struct AdjointReferenceResult {
  std::vector<double> x;    // x(t0 + horizon)
  std::vector<double> adj;  // seed^T dx(t0 + horizon)/d(x0, u, p)
};

// BDF with the dense direct solver and the problem's Jacobian, both ways, at
// rtol = atol = tol. Throws std::runtime_error when CVODES reports a failure.
AdjointReferenceResult cvodes_adjoint(const OdeProblem& problem, double t0, double horizon,
                                      const std::vector<double>& x0, const std::vector<double>& u,
                                      const std::vector<double>& p, const std::vector<double>& seed,
                                      double tol = 1e-12);

}  // namespace irkgen_test
