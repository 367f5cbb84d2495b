// irkgen's esdirk4 against its peer, ARKODE's ARKStep with the same Butcher
// table (ARK436L2SA_DIRK_6_3_4) at the same fixed step, its Newton solver
// with the dense direct linear solver and the model's analytic Jacobian,
// re-initialised per call: the crane and the chain of 4 masses over 0.1 s in
// 10 steps. ARKODE has no forward sensitivities, so esdirk4 is timed with
// --sens none (like with like) and with IFT-R, and IFT-R with the embedded
// pair's --error-estimate against IFT-R alone. The variants are timed in
// interleaved rounds; the ratios are those of each round, median and range.
#include <algorithm>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <arkode/arkode_butcher_dirk.h>

#include "arkode_chain_esdirk4_estimate_integrator.h"
#include "arkode_chain_esdirk4_iftr_integrator.h"
#include "arkode_chain_esdirk4_none_integrator.h"
#include "arkode_crane_esdirk4_estimate_integrator.h"
#include "arkode_crane_esdirk4_iftr_integrator.h"
#include "arkode_crane_esdirk4_none_integrator.h"
#include "arkode_solver.h"
#include "model_scenarios.h"
#include "reference.h"
#include "timing.h"

namespace {

using Vector = std::vector<double>;
constexpr double kHorizon = 0.1;
constexpr int kSteps = 10;
constexpr int kRounds = 7;

#define IRKGEN_ARKODE_CASE(model, NX, NU)                                                                       \
  Case {                                                                                                        \
    #model, NX, NU,                                                                                             \
        [](const double* x0, const double* u, double* x) {                                                      \
          static arkode_##model##_esdirk4_none_memory mem;                                                      \
          return arkode_##model##_esdirk4_none_integrate(&mem, 0.0, x0, u, nullptr, x, nullptr);               \
        },                                                                                                      \
        [](const double* x0, const double* u, double* x) {                                                      \
          static arkode_##model##_esdirk4_iftr_memory mem;                                                      \
          static double dx[NX * (NX + NU)];                                                                     \
          return arkode_##model##_esdirk4_iftr_integrate(&mem, 0.0, x0, u, nullptr, x, dx);                     \
        },                                                                                                      \
        [](const double* x0, const double* u, double* x) {                                                      \
          static arkode_##model##_esdirk4_estimate_memory mem;                                                  \
          static double dx[NX * (NX + NU)];                                                                     \
          return arkode_##model##_esdirk4_estimate_integrate(&mem, 0.0, x0, u, nullptr, x, dx);                 \
        },                                                                                                      \
        [](double t, const double* x, const double* u, const double* p, double* f) {                            \
          arkode_##model##_esdirk4_none_rhs(t, x, u, p, f);                                                     \
        },                                                                                                      \
        [](double t, const double* x, const double* u, const double* p, double* j) {                            \
          arkode_##model##_esdirk4_none_rhs_jacobian(t, x, u, p, j);                                            \
        }                                                                                                       \
  }

struct Case {
  const char* model;
  int nx, nu;
  std::function<int(const double*, const double*, double*)> none, iftr, estimate;
  std::function<void(double, const double*, const double*, const double*, double*)> rhs, jacobian;
};

using irkgen_bench::median;
using irkgen_bench::spread;

}  // namespace

int main() {
  const std::vector<Case> cases{IRKGEN_ARKODE_CASE(crane, 8, 2), IRKGEN_ARKODE_CASE(chain, 15, 3)};
  std::printf("esdirk4 (ARK436L2SA's implicit table) over 0.1 s in %d fixed steps: irkgen at -O2 against ARKODE's\n"
              "ARKStep (dense direct solver, analytic Jacobian, re-initialised per call, rtol = atol = 1e-10);\n"
              "%d interleaved rounds, each the median of 15 batches; ratios per round, median (range)\n\n",
              kSteps, kRounds);
  std::printf("%-6s %12s %12s %12s %22s %22s %22s %12s\n", "model", "ARKODE us/st", "none us/st", "ift-r us/st",
              "ARKODE / none", "ARKODE / ift-r", "estimate / ift-r", "max rel diff");
  for (const Case& c : cases) {
    const irkgen_test::Scenario s = irkgen_test::scenario(c.model);
    irkgen_test::OdeProblem problem;
    problem.nx = c.nx;
    problem.nu = c.nu;
    problem.rhs = c.rhs;
    problem.jacobian = c.jacobian;
    irkgen_test::ArkodeOptions options;
    options.table = ARKODE_ARK436L2SA_DIRK_6_3_4;
    irkgen_test::ArkodeSolver arkode(problem, options);
    Vector x_none(static_cast<std::size_t>(c.nx)), x_iftr(x_none.size());
    const Vector x_arkode = arkode.solve(0.0, kHorizon, kSteps, s.x0, s.u, {});
    if (arkode.steps_taken() != kSteps) std::printf("ARKODE took %ld steps, not %d\n", arkode.steps_taken(), kSteps);
    if (c.none(s.x0.data(), s.u.data(), x_none.data()) != 0 || c.iftr(s.x0.data(), s.u.data(), x_iftr.data()) != 0) {
      std::printf("%s: irkgen returned a nonzero status\n", c.model);
      return 1;
    }
    double diff = 0;
    for (std::size_t i = 0; i < x_none.size(); ++i)
      diff = std::max({diff, std::abs(x_none[i] - x_arkode[i]) / std::max(1.0, std::abs(x_arkode[i])),
                       std::abs(x_iftr[i] - x_arkode[i]) / std::max(1.0, std::abs(x_arkode[i]))});
    std::vector<double> t_arkode, t_none, t_iftr, over_none, over_iftr, estimate_cost;
    Vector x(x_none.size());
    for (int round = 0; round < kRounds; ++round) {
      t_arkode.push_back(irkgen_bench::median_us([&] { arkode.solve(0.0, kHorizon, kSteps, s.x0, s.u, {}); }) / kSteps);
      t_none.push_back(irkgen_bench::median_us([&] { c.none(s.x0.data(), s.u.data(), x.data()); }) / kSteps);
      t_iftr.push_back(irkgen_bench::median_us([&] { c.iftr(s.x0.data(), s.u.data(), x.data()); }) / kSteps);
      over_none.push_back(t_arkode.back() / t_none.back());
      over_iftr.push_back(t_arkode.back() / t_iftr.back());
      estimate_cost.push_back(irkgen_bench::median_us([&] { c.estimate(s.x0.data(), s.u.data(), x.data()); }) /
                              kSteps / t_iftr.back());
    }
    std::printf("%-6s %12.3f %12.3f %12.3f %22s %22s %22s %12.1e\n", c.model, median(t_arkode), median(t_none),
                median(t_iftr), spread(over_none).c_str(), spread(over_iftr).c_str(), spread(estimate_cost).c_str(),
                diff);
  }
  return 0;
}
