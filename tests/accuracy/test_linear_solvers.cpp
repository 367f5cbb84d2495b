// --linear-solver qr against the default LU: both solve the same Newton
// systems, so with converged iterations the states and sensitivities agree to
// rounding; the gl2 step of a linear model is its stability function either way.
#include <cmath>

#include "scenarios.h"

namespace irkgen_test {
namespace {

void expect_same_results(const char* lu, const char* qr) {
  const GeneratedIntegrator& a = integrator(lu);
  const GeneratedIntegrator& b = integrator(qr);
  const RunResult ra = run(a), rb = run(b);
  for (int r = 0; r < a.nx; ++r)
    EXPECT_NEAR(rb.x[r], ra.x[r], 1e-12 * (1 + std::fabs(ra.x[r]))) << qr << ": x[" << r << "]";
  for (int r = 0; r < a.nz; ++r)
    EXPECT_NEAR(rb.z[r], ra.z[r], 1e-12 * (1 + std::fabs(ra.z[r]))) << qr << ": z[" << r << "]";
  expect_close(rb.dx, ra.dx, a.nx, a.nw(), 1e-9, qr);
  if (a.nz > 0) expect_close(rb.dz, ra.dz, a.nz, a.nw(), 1e-9, qr);
}

TEST(LinearSolver, QrAgreesWithLuOnAnOde) { expect_same_results("crane_gl4_n5_newton6", "crane_gl4_n5_newton6_qr"); }

TEST(LinearSolver, QrAgreesWithLuOnADae) {
  expect_same_results("pendulum_radau5_n5_newton6", "pendulum_radau5_n5_newton6_qr");
}

TEST(LinearSolver, QrStepOfALinearModelIsTheStabilityFunction) {
  // gl2: x_1 = R(hJ) x_0 with R(Z) = (I - Z/2)^-1 (I + Z/2), J = [k c; c k],
  // whose eigenvalues k +- c act on (x + y) and (x - y).
  const GeneratedIntegrator& g = integrator("coupled_linear_gl2_n1_qr");
  const Scenario s = scenario("coupled_linear");
  const RunResult r = run(g);
  const double h = 0.1, k = s.p[0], c = s.p[1];
  auto R = [h](double z) { return (1 + h * z / 2) / (1 - h * z / 2); };
  const double sum = (s.x0[0] + s.x0[1]) * R(k + c), difference = (s.x0[0] - s.x0[1]) * R(k - c);
  EXPECT_NEAR(r.x[0], (sum + difference) / 2, 1e-14);
  EXPECT_NEAR(r.x[1], (sum - difference) / 2, 1e-14);
}

}  // namespace
}  // namespace irkgen_test
