// DAE benchmark (thesis Tables 6.6-6.7 at 1e-3 and 1e-6): the generated gl2,
// gl4 and gl6 integrators with IFT-R sensitivities of (x, z) for the pendulum
// and the kite DAE over 1 s, timed natively, next to IDAS with forward
// sensitivities at the loosest tolerance that reaches the same accuracy.
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench_kite_dae_gl2_e3_integrator.h"
#include "bench_kite_dae_gl2_e6_integrator.h"
#include "bench_kite_dae_gl4_e3_integrator.h"
#include "bench_kite_dae_gl4_e6_integrator.h"
#include "bench_kite_dae_gl6_e3_integrator.h"
#include "bench_kite_dae_gl6_e6_integrator.h"
#include "bench_pendulum_gl2_e3_integrator.h"
#include "bench_pendulum_gl2_e6_integrator.h"
#include "bench_pendulum_gl4_e3_integrator.h"
#include "bench_pendulum_gl4_e6_integrator.h"
#include "bench_pendulum_gl6_e3_integrator.h"
#include "bench_pendulum_gl6_e6_integrator.h"
#include "dae_reference.h"
#include "model_scenarios.h"
#include "tolerance_sweep.h"

namespace {

using Vector = std::vector<double>;
using irkgen_test::Scenario;

struct Integrator {
  const char* model;
  const char* method;
  int steps;
  double accuracy;
  int nx, nz, nw;
  std::function<int(const Scenario& s, double* x, double* dx, double* z, double* dz)> call;
  irkgen_test::DaeProblem problem;
};

// The problem's residual functions are those of the integrator itself; its
// step count was found when it was built (bench/generate_at_fewest_steps.py).
#define IRKGEN_DAE_ENTRY(prefix, MACRO, model, method, accuracy)                                                     \
  Integrator {                                                                                                       \
    model, method, MACRO##STEPS, accuracy, MACRO##NX, MACRO##NZ, MACRO##NW,                                       \
        [](const Scenario& s, double* x, double* dx, double* z, double* dz) {                                        \
          static prefix##memory mem;                                                                                 \
          return prefix##integrate(&mem, 0.0, s.x0.data(), s.z0.data(), s.u.data(), nullptr, x, dx, z, dz);          \
        },                                                                                                           \
        irkgen_test::DaeProblem {                                                                                    \
      MACRO##NX, MACRO##NZ, MACRO##NU, MACRO##NP, prefix##residual, prefix##residual_jacobian                    \
    }                                                                                                                \
  }

irkgen_bench::SweepPoint idas_at(const irkgen_test::DaeProblem& problem, const Scenario& s, double accuracy,
                                 const Vector& ref) {
  return irkgen_bench::loosest_tolerance(accuracy, ref, [&](const irkgen_test::ReferenceOptions& o) {
    auto solver = std::make_shared<irkgen_test::IdasSolver>(problem, o);
    return [solver, &s] { return solver->solve(0.0, 1.0, s.x0, s.z0, s.u, s.p); };
  });
}

}  // namespace

int main() {
  const std::vector<Integrator> integrators{
      IRKGEN_DAE_ENTRY(bench_pendulum_gl2_e3_, BENCH_PENDULUM_GL2_E3_, "pendulum", "gl2", 1e-3),
      IRKGEN_DAE_ENTRY(bench_pendulum_gl4_e3_, BENCH_PENDULUM_GL4_E3_, "pendulum", "gl4", 1e-3),
      IRKGEN_DAE_ENTRY(bench_pendulum_gl6_e3_, BENCH_PENDULUM_GL6_E3_, "pendulum", "gl6", 1e-3),
      IRKGEN_DAE_ENTRY(bench_pendulum_gl2_e6_, BENCH_PENDULUM_GL2_E6_, "pendulum", "gl2", 1e-6),
      IRKGEN_DAE_ENTRY(bench_pendulum_gl4_e6_, BENCH_PENDULUM_GL4_E6_, "pendulum", "gl4", 1e-6),
      IRKGEN_DAE_ENTRY(bench_pendulum_gl6_e6_, BENCH_PENDULUM_GL6_E6_, "pendulum", "gl6", 1e-6),
      IRKGEN_DAE_ENTRY(bench_kite_dae_gl2_e3_, BENCH_KITE_DAE_GL2_E3_, "kite_dae", "gl2", 1e-3),
      IRKGEN_DAE_ENTRY(bench_kite_dae_gl4_e3_, BENCH_KITE_DAE_GL4_E3_, "kite_dae", "gl4", 1e-3),
      IRKGEN_DAE_ENTRY(bench_kite_dae_gl6_e3_, BENCH_KITE_DAE_GL6_E3_, "kite_dae", "gl6", 1e-3),
      IRKGEN_DAE_ENTRY(bench_kite_dae_gl2_e6_, BENCH_KITE_DAE_GL2_E6_, "kite_dae", "gl2", 1e-6),
      IRKGEN_DAE_ENTRY(bench_kite_dae_gl4_e6_, BENCH_KITE_DAE_GL4_E6_, "kite_dae", "gl4", 1e-6),
      IRKGEN_DAE_ENTRY(bench_kite_dae_gl6_e6_, BENCH_KITE_DAE_GL6_E6_, "kite_dae", "gl6", 1e-6),
  };
  std::printf("DAEs over 1 s with sensitivities d(x, z)(T)/d(x0, u) (thesis Tables 6.6-6.7); generated code at -O2\n");
  std::printf("%-9s %-8s %-6s %6s %10s %12s %12s\n", "model", "accuracy", "method", "steps", "error", "us/call", "us/step");
  for (const char* model : {"pendulum", "kite_dae"}) {
    const Scenario s = irkgen_test::scenario(model);
    const Integrator* any = nullptr;
    for (const Integrator& g : integrators)
      if (std::string(g.model) == model) any = &g;
    irkgen_test::ReferenceOptions tight;
    tight.rtol = tight.atol = 1e-12;
    tight.sensitivities = false;
    const Vector ref = irkgen_test::idas_solve(any->problem, 0.0, 1.0, s.x0, s.z0, s.u, s.p, tight).x;
    for (double accuracy : {1e-3, 1e-6}) {
      double best = 1e300;
      for (const Integrator& g : integrators) {
        if (g.accuracy != accuracy || std::string(g.model) != model) continue;
        Vector x(static_cast<std::size_t>(g.nx)), dx(static_cast<std::size_t>(g.nx * g.nw));
        Vector z(static_cast<std::size_t>(g.nz)), dz(static_cast<std::size_t>(g.nz * g.nw));
        if (g.call(s, x.data(), dx.data(), z.data(), dz.data()) != 0) return 1;
        const double error = irkgen_test::max_relative_error(x, ref);
        const double us = irkgen_bench::median_us([&] { g.call(s, x.data(), dx.data(), z.data(), dz.data()); });
        best = std::fmin(best, us);
        std::printf("%-9s %-8.0e %-6s %6d %10.2e %12.3f %12.4f\n", model, accuracy, g.method, g.steps, error, us,
                    us / g.steps);
      }
      const irkgen_bench::SweepPoint c = idas_at(any->problem, s, accuracy, ref);
      std::printf("%-9s %-8.0e %-6s %6ld %10.2e %12.3f %12s   (rtol = atol = %.1e, simultaneous sensitivities)\n",
                  model, accuracy, "IDAS", c.steps, c.error, c.us, "-", c.tolerance);
      std::printf("%-9s %-8.0e speed-up of the fastest irkgen integrator over IDAS: %.0fx\n\n", model, accuracy,
                  c.us / best);
    }
  }
  return 0;
}
