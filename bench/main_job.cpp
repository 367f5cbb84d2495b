// The README's main job: the crane integrator generated with the default
// options, run once, checked against CVODES and timed.
#include <cmath>
#include <cstdio>
#include <vector>

#include "crane_integrator.h"
#include "reference.h"
#include "model_scenarios.h"
#include "timing.h"

int main() {
  const std::vector<double> x0 = irkgen_test::scenario("crane").x0;  // thesis 6.1.2
  const std::vector<double> u{0.1, -0.2};  // nonzero, so that d x / d u shows
  const char* const names[CRANE_NX] = {"xT", "vT", "xL", "vL", "phi", "omega", "uT", "uL"};
  static crane_memory mem;
  crane_real x[CRANE_NX], dx[CRANE_NX * CRANE_NW];
  crane_init(&mem);
  const int status = crane_integrate(&mem, 0.0, x0.data(), u.data(), nullptr, x, dx);
  std::printf("irkgen main job: models/crane.irk, gl4, %d step(s) over %g s, IFT-R sensitivities, double\n",
              CRANE_STEPS, CRANE_HORIZON);
  std::printf("status %d\n", status);
  if (status != CRANE_STATUS_OK) return 1;
  std::printf("x(T):\n");
  for (int i = 0; i < CRANE_NX; ++i) std::printf("  %-6s % .15f\n", names[i], x[i]);
  std::printf("d omega(T) / d (x0, u):\n ");
  for (int j = 0; j < CRANE_NW; ++j) std::printf(" % .6e", dx[5 * CRANE_NW + j]);
  std::printf("\n");

  irkgen_test::OdeProblem problem;
  problem.nx = CRANE_NX;
  problem.nu = CRANE_NU;
  problem.np = CRANE_NP;
  problem.rhs = [](double t, const double* xx, const double* uu, const double* p, double* f) { crane_rhs(t, xx, uu, p, f); };
  problem.jacobian = [](double t, const double* xx, const double* uu, const double* p, double* j) {
    crane_rhs_jacobian(t, xx, uu, p, j);
  };
  irkgen_test::ReferenceOptions tight;
  const irkgen_test::ReferenceResult ref = irkgen_test::cvodes_solve(problem, 0.0, CRANE_HORIZON, x0, u, {}, tight);
  double sens_error = 0, sens_scale = 0;
  for (std::size_t k = 0; k < ref.dx.size(); ++k) {
    sens_error = std::fmax(sens_error, std::fabs(dx[k] - ref.dx[k]));
    sens_scale = std::fmax(sens_scale, std::fabs(ref.dx[k]));
  }
  std::printf("error against CVODES (BDF, rtol = atol = 1e-12):\n");
  std::printf("  states: max_i |x_i - x_ref_i| / |x_ref_i| = %.3e\n",
              irkgen_test::max_relative_error(std::vector<double>(x, x + CRANE_NX), ref.x));
  std::printf("  sensitivities: max |dx - dx_ref| / max |dx_ref| = %.3e\n", sens_error / sens_scale);
  const double us = irkgen_bench::median_us([&] { crane_integrate(&mem, 0.0, x0.data(), u.data(), nullptr, x, dx); });
  std::printf("time per call: %.3f us, per step: %.3f us (median of 15 batches)\n", us, us / CRANE_STEPS);
  return 0;
}
