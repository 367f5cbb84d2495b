// Helpers shared by the accuracy tests: running a generated integrator on its
// model's scenario (tests/support/scenarios.h) and the CVODES reference.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "integrator_catalog.h"
#include "model_scenarios.h"

namespace irkgen_test {

struct RunResult {
  std::vector<double> x, dx;
};

// One call of a generated integrator on its model's scenario (or the given
// inputs); fails the test on a nonzero status.
inline RunResult run(const GeneratedIntegrator& g, const Scenario& s) {
  RunResult r;
  r.x.assign(static_cast<std::size_t>(g.nx), 0.0);
  r.dx.assign(static_cast<std::size_t>(g.nx * g.nw()), 0.0);
  const int status = g.integrate(0.0, s.x0.data(), s.u.data(), s.p.data(), r.x.data(), r.dx.data());
  EXPECT_EQ(status, 0) << g.name;
  return r;
}

inline RunResult run(const GeneratedIntegrator& g) { return run(g, scenario(g.model)); }

// A tight CVODES solution of the integrator's model over its horizon.
inline ReferenceResult reference(const GeneratedIntegrator& g, bool sensitivities = false, double tol = 1e-13) {
  const Scenario s = scenario(g.model);
  ReferenceOptions o;
  o.rtol = tol;
  o.atol = tol;
  o.sensitivities = sensitivities;
  return cvodes_solve(g.problem(), 0.0, g.horizon, s.x0, s.u, s.p, o);
}

}  // namespace irkgen_test
