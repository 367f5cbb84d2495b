// Multi-rate measurements (thesis Table 6.9 and Figure 6.9): the kite DAE
// over 1 s with its position, the tether end, needed at 1 kHz. Each
// collocation method takes the fewest steps that reach a state accuracy and
// gives the 1000 positions by continuous output (thesis Alg. 5.1-5.2), with
// IFT-R sensitivities of the states and of the outputs. Next to it: the
// reference cost, 1000 steps of the same method (a step per measurement).
//
// Usage: bench_continuous_output [CSV]   (CSV: the rows, for the plot script)
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "bench_output_headers.inc"
#include "dae_reference.h"
#include "model_scenarios.h"
#include "timing.h"

namespace {

using Vector = std::vector<double>;
using irkgen_test::Scenario;

constexpr int kPoints = 1000;  // the position at 1 kHz over 1 s

struct Integrator {
  const char* method;
  int steps;
  double accuracy;  // the state accuracy its step count was chosen for; 0: a reference (1000 steps, no output)
  int nx, nz, nw, ny;
  std::function<int(const Scenario& s, double* x, double* dx, double* z, double* dz, double* y, double* dy)> call;
  irkgen_test::DaeProblem problem;
  void (*output)(double t, const double* xdot, const double* x, const double* z, const double* u, const double* p,
                 double* y);
};

#define IRKGEN_CALL_ARGUMENTS &mem, 0.0, s.x0.data(), s.z0.data(), s.u.data(), nullptr, x, dx, z, dz
#define IRKGEN_MEMBERS(MACRO, method, steps, accuracy, ny) method, steps, accuracy, MACRO##NX, MACRO##NZ, MACRO##NW, ny
#define IRKGEN_PROBLEM(prefix, MACRO)                                                                                  \
  irkgen_test::DaeProblem { MACRO##NX, MACRO##NZ, MACRO##NU, MACRO##NP, prefix##residual, prefix##residual_jacobian }

// An integrator with the position group, at the step count found when it
// was built (bench/generate_at_fewest_steps.py).
#define IRKGEN_OUTPUT_ENTRY(prefix, MACRO, method, accuracy)                                                           \
  Integrator {                                                                                                         \
    IRKGEN_MEMBERS(MACRO, method, MACRO##STEPS, accuracy, MACRO##position_NY),                                        \
        [](const Scenario& s, double* x, double* dx, double* z, double* dz, double* y, double* dy) {                   \
          static prefix##memory mem;                                                                                   \
          return prefix##integrate(IRKGEN_CALL_ARGUMENTS, y, dy);                                                      \
        },                                                                                                             \
        IRKGEN_PROBLEM(prefix, MACRO), prefix##position_output                                                        \
  }

// 1000 steps of a method without continuous output.
#define IRKGEN_REFERENCE_ENTRY(prefix, MACRO, method, steps)                                                           \
  Integrator {                                                                                                         \
    IRKGEN_MEMBERS(MACRO, method, steps, 0.0, 0),                                                                      \
        [](const Scenario& s, double* x, double* dx, double* z, double* dz, double*, double*) {                        \
          static prefix##memory mem;                                                                                   \
          return prefix##integrate(IRKGEN_CALL_ARGUMENTS);                                                             \
        },                                                                                                             \
        IRKGEN_PROBLEM(prefix, MACRO), nullptr                                                                         \
  }

struct Row {
  const Integrator* g;
  double state_error, output_error, us, reference_us;
};

// Thesis 6.2.3: the maximum relative error over the components, and for the
// outputs its mean over the grid points.
double max_relative(const double* a, const double* b, int n) {
  double e = 0;
  for (int i = 0; i < n; ++i) e = std::fmax(e, std::fabs(a[i] - b[i]) / std::fabs(b[i]));
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<Integrator> integrators{
#include "bench_output_entries.inc"
  };
  const Scenario s = irkgen_test::scenario("kite_dae");
  const Integrator& any = integrators.front();
  irkgen_test::ReferenceOptions tight;
  tight.rtol = tight.atol = 1e-12;
  tight.sensitivities = false;
  Vector times;
  for (int j = 1; j <= kPoints; ++j) times.push_back(static_cast<double>(j) / kPoints);
  irkgen_test::IdasSolver idas(any.problem, tight);
  const std::vector<irkgen_test::DaeReferenceResult> ref = idas.solve_at(0.0, times, s.x0, s.z0, s.u, s.p);
  Vector y_ref;
  for (int j = 0; j < kPoints; ++j) {
    const irkgen_test::DaeReferenceResult& r = ref[static_cast<std::size_t>(j)];
    Vector y(static_cast<std::size_t>(any.ny));
    any.output(times[static_cast<std::size_t>(j)], r.xdot.data(), r.x.data(), r.z.data(), s.u.data(), s.p.data(),
               y.data());
    y_ref.insert(y_ref.end(), y.begin(), y.end());
  }

  std::vector<Row> rows;
  std::vector<std::pair<std::string, double>> reference_us;
  for (const Integrator& g : integrators) {
    Vector x(static_cast<std::size_t>(g.nx)), dx(static_cast<std::size_t>(g.nx * g.nw));
    Vector z(static_cast<std::size_t>(g.nz)), dz(static_cast<std::size_t>(g.nz * g.nw));
    Vector y(static_cast<std::size_t>(kPoints * g.ny + 1)), dy(static_cast<std::size_t>(kPoints * g.ny * g.nw + 1));
    const auto call = [&] { return g.call(s, x.data(), dx.data(), z.data(), dz.data(), y.data(), dy.data()); };
    if (call() != 0) {
      std::fprintf(stderr, "%s with %d steps: nonzero status\n", g.method, g.steps);
      return 1;
    }
    const double us = irkgen_bench::median_us(call, 9);
    if (g.accuracy == 0) {
      reference_us.emplace_back(g.method, us);
      continue;
    }
    double output_error = 0;
    for (int j = 0; j < kPoints; ++j)
      output_error += max_relative(&y[static_cast<std::size_t>(j * g.ny)], &y_ref[static_cast<std::size_t>(j * g.ny)], g.ny);
    rows.push_back({&g, max_relative(x.data(), ref.back().x.data(), g.nx), output_error / kPoints, us, 0});
  }
  for (Row& r : rows)
    for (const auto& [method, us] : reference_us)
      if (method == r.g->method) r.reference_us = us;

  std::printf("Kite DAE over 1 s, position at 1 kHz by continuous output, IFT-R sensitivities of x, z and the 3000\n"
              "outputs (thesis Table 6.9); errors against IDAS at 1e-12: states at T (max relative), outputs (mean\n"
              "over the 1000 points of the max relative error); reference = 1000 steps of the method, no output.\n");
  std::printf("%-9s %-7s %6s %12s %12s %12s %14s %8s\n", "accuracy", "method", "steps", "error x", "error y",
              "us/call", "reference us", "ratio");
  std::FILE* csv = argc > 1 ? std::fopen(argv[1], "w") : nullptr;
  if (csv) std::fprintf(csv, "accuracy,method,steps,state_error,output_error,us,reference_us\n");
  for (const Row& r : rows) {
    std::printf("%-9.0e %-7s %6d %12.2e %12.2e %12.1f %14.1f %8.3f\n", r.g->accuracy, r.g->method, r.g->steps,
                r.state_error, r.output_error, r.us, r.reference_us, r.us / r.reference_us);
    if (csv)
      std::fprintf(csv, "%g,%s,%d,%.3e,%.3e,%.2f,%.2f\n", r.g->accuracy, r.g->method, r.g->steps, r.state_error,
                   r.output_error, r.us, r.reference_us);
  }
  if (csv) std::fclose(csv);
  return 0;
}
