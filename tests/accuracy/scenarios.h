// Helpers shared by the accuracy tests: running a generated integrator on its
// model's scenario (tests/support/model_scenarios.h), its central
// differences, and the CVODES and IDAS references.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "integrator_catalog.h"
#include "model_scenarios.h"

namespace irkgen_test {

struct RunResult {
  int status = -1;
  std::vector<double> x, dx, z, dz;
};

// One call of a generated integrator on its model's scenario (or the given
// inputs) at t0; fails the test on a nonzero status unless `status_may_fail`.
inline RunResult run(const GeneratedIntegrator& g, const Scenario& s, double t0 = 0.0, bool status_may_fail = false) {
  RunResult r;
  r.x.assign(static_cast<std::size_t>(g.nx), 0.0);
  r.dx.assign(static_cast<std::size_t>(g.nx * g.nw()), 0.0);
  r.z.assign(static_cast<std::size_t>(g.nz), 0.0);
  r.dz.assign(static_cast<std::size_t>(g.nz * g.nw()), 0.0);
  r.status = g.integrate_dae(t0, s.x0.data(), s.z0.data(), s.u.data(), s.p.data(), r.x.data(), r.dx.data(),
                             r.z.data(), r.dz.data());
  if (!status_may_fail) {
    EXPECT_EQ(r.status, 0) << g.name;
  }
  return r;
}

inline RunResult run(const GeneratedIntegrator& g) { return run(g, scenario(g.model)); }

// Central differences of the generated integrator in every direction w =
// (x0, u, p): dx and dz, row-major like the integrator's own.
inline RunResult central_differences(const GeneratedIntegrator& g, const Scenario& s) {
  const int nx = g.nx, nz = g.nz, nw = g.nw();
  RunResult fd;
  fd.dx.assign(static_cast<std::size_t>(nx * nw), 0.0);
  fd.dz.assign(static_cast<std::size_t>(nz * nw), 0.0);
  for (int w = 0; w < nw; ++w) {
    Scenario plus = s, minus = s;
    std::vector<double>* vp = w < nx ? &plus.x0 : w < nx + g.nu ? &plus.u : &plus.p;
    std::vector<double>* vm = w < nx ? &minus.x0 : w < nx + g.nu ? &minus.u : &minus.p;
    const std::size_t j = static_cast<std::size_t>(w < nx ? w : w < nx + g.nu ? w - nx : w - nx - g.nu);
    const double h = 1e-5 * std::fmax(1.0, std::fabs((*vp)[j]));
    (*vp)[j] += h;
    (*vm)[j] -= h;
    const RunResult rp = run(g, plus), rm = run(g, minus);
    for (int i = 0; i < nx; ++i)
      fd.dx[static_cast<std::size_t>(i * nw + w)] = (rp.x[static_cast<std::size_t>(i)] - rm.x[static_cast<std::size_t>(i)]) / (2 * h);
    for (int i = 0; i < nz; ++i)
      fd.dz[static_cast<std::size_t>(i * nw + w)] = (rp.z[static_cast<std::size_t>(i)] - rm.z[static_cast<std::size_t>(i)]) / (2 * h);
  }
  return fd;
}

// |a - b| <= tol * scale per entry of an n x nw matrix, with the scale of an
// entry the larger of its own magnitude and a thousandth of its row's largest
// entry (entries that are zero by structure are compared at the row's scale).
inline void expect_close(const std::vector<double>& a, const std::vector<double>& b, int n, int nw, double tol,
                         const std::string& what) {
  for (int i = 0; i < n; ++i) {
    double row = 0;
    for (int w = 0; w < nw; ++w) row = std::fmax(row, std::fabs(b[static_cast<std::size_t>(i * nw + w)]));
    for (int w = 0; w < nw; ++w) {
      const std::size_t k = static_cast<std::size_t>(i * nw + w);
      const double scale = std::fmax(std::fabs(b[k]), 1e-3 * row);
      EXPECT_LE(std::fabs(a[k] - b[k]), tol * scale) << what << ": row " << i << ", d / d w" << w << " = " << a[k]
                                                     << ", expected " << b[k];
    }
  }
}

// A tight CVODES solution of the integrator's model over its horizon.
inline ReferenceResult reference(const GeneratedIntegrator& g, bool sensitivities = false, double tol = 1e-13) {
  const Scenario s = scenario(g.model);
  ReferenceOptions o;
  o.rtol = tol;
  o.atol = tol;
  o.sensitivities = sensitivities;
  return cvodes_solve(g.problem(), 0.0, g.horizon, s.x0, s.u, s.p, o);
}

// A tight IDAS solution of a DAE-form integrator's model over its horizon.
inline DaeReferenceResult dae_reference(const GeneratedIntegrator& g, bool sensitivities = false, double tol = 1e-12) {
  const Scenario s = scenario(g.model);
  ReferenceOptions o;
  o.rtol = tol;
  o.atol = tol;
  o.sensitivities = sensitivities;
  return idas_solve(g.dae_problem(), 0.0, g.horizon, s.x0, s.z0, s.u, s.p, o);
}

}  // namespace irkgen_test
