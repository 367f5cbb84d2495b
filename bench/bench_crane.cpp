// Crane benchmark (thesis Table 6.4 at 1e-3 and 1e-6): the generated gl2, gl4
// and gl6 integrators with IFT-R sensitivities, timed natively, next to
// CVODES with forward sensitivities at the loosest tolerance that reaches
// the same accuracy.
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench_crane_gl2_e3_integrator.h"
#include "bench_crane_gl2_e6_integrator.h"
#include "bench_crane_gl4_e3_integrator.h"
#include "bench_crane_gl4_e6_integrator.h"
#include "bench_crane_gl6_e3_integrator.h"
#include "bench_crane_gl6_e6_integrator.h"
#include "reference.h"
#include "model_scenarios.h"
#include "tolerance_sweep.h"

namespace {

using Vector = std::vector<double>;

struct Integrator {
  const char* method;
  int steps;
  double accuracy;
  std::function<int(const double* x0, const double* u, double* x, double* dx)> call;
};

// The step count was found when the integrator was built (bench/generate_at_fewest_steps.py).
#define IRKGEN_BENCH_ENTRY(prefix, MACRO, method, accuracy)                                         \
  Integrator {                                                                                      \
    method, MACRO##STEPS, accuracy, [](const double* x0, const double* u, double* x, double* dx) {  \
      static prefix##memory mem;                                                                    \
      return prefix##integrate(&mem, 0.0, x0, u, nullptr, x, dx);                                   \
    }                                                                                               \
  }

const Vector kX0 = irkgen_test::scenario("crane").x0;  // thesis 6.1.2, u = 0 as in the table tests
const Vector kU = irkgen_test::scenario("crane").u;
constexpr double kHorizon = 0.1;

irkgen_test::OdeProblem crane_problem() {
  irkgen_test::OdeProblem p;
  p.nx = 8;
  p.nu = 2;
  p.rhs = [](double t, const double* x, const double* u, const double* pp, double* f) {
    bench_crane_gl4_e3_rhs(t, x, u, pp, f);
  };
  p.jacobian = [](double t, const double* x, const double* u, const double* pp, double* j) {
    bench_crane_gl4_e3_rhs_jacobian(t, x, u, pp, j);
  };
  return p;
}

irkgen_bench::SweepPoint cvodes_at(double accuracy, const Vector& ref) {
  return irkgen_bench::loosest_tolerance(accuracy, ref, [](const irkgen_test::ReferenceOptions& o) {
    auto solver = std::make_shared<irkgen_test::CvodesSolver>(crane_problem(), o);
    return [solver] { return solver->solve(0.0, kHorizon, kX0, kU, {}); };
  });
}

}  // namespace

int main() {
  const std::vector<Integrator> integrators{
      IRKGEN_BENCH_ENTRY(bench_crane_gl2_e3_, BENCH_CRANE_GL2_E3_, "gl2", 1e-3),
      IRKGEN_BENCH_ENTRY(bench_crane_gl4_e3_, BENCH_CRANE_GL4_E3_, "gl4", 1e-3),
      IRKGEN_BENCH_ENTRY(bench_crane_gl6_e3_, BENCH_CRANE_GL6_E3_, "gl6", 1e-3),
      IRKGEN_BENCH_ENTRY(bench_crane_gl2_e6_, BENCH_CRANE_GL2_E6_, "gl2", 1e-6),
      IRKGEN_BENCH_ENTRY(bench_crane_gl4_e6_, BENCH_CRANE_GL4_E6_, "gl4", 1e-6),
      IRKGEN_BENCH_ENTRY(bench_crane_gl6_e6_, BENCH_CRANE_GL6_E6_, "gl6", 1e-6),
  };
  irkgen_test::ReferenceOptions tight;
  tight.rtol = tight.atol = 1e-13;
  tight.sensitivities = false;
  const Vector ref = irkgen_test::cvodes_solve(crane_problem(), 0.0, kHorizon, kX0, kU, {}, tight).x;

  std::printf("Crane over 0.1 s with sensitivities d x(T)/d(x0, u) (thesis Table 6.4); generated code at -O2\n");
  std::printf("%-8s %-6s %6s %10s %12s %12s\n", "accuracy", "method", "steps", "error", "us/call", "us/step");
  for (double accuracy : {1e-3, 1e-6}) {
    double best = 1e300;
    for (const Integrator& g : integrators) {
      if (g.accuracy != accuracy) continue;
      Vector x(8), dx(80);
      if (g.call(kX0.data(), kU.data(), x.data(), dx.data()) != 0) return 1;
      const double error = irkgen_test::max_relative_error(x, ref);
      const double us = irkgen_bench::median_us([&] { g.call(kX0.data(), kU.data(), x.data(), dx.data()); });
      best = std::fmin(best, us);
      std::printf("%-8.0e %-6s %6d %10.2e %12.3f %12.4f\n", accuracy, g.method, g.steps, error, us, us / g.steps);
    }
    const irkgen_bench::SweepPoint c = cvodes_at(accuracy, ref);
    std::printf("%-8.0e %-6s %6ld %10.2e %12.3f %12s   (rtol = atol = %.1e, simultaneous sensitivities)\n", accuracy,
                "CVODES", c.steps, c.error, c.us, "-", c.tolerance);
    std::printf("%-8.0e speed-up of the fastest irkgen integrator over CVODES: %.0fx\n\n", accuracy, c.us / best);
  }
  return 0;
}
