// Empirical convergence orders of the generated code: for step counts N, 2N,
// 4N the order estimate is log2(|x_N - x_2N| / |x_2N - x_4N|), which needs no
// reference solution. Each method must come within 0.3 of its order, on the
// smooth ODE and, for the implicit methods, on the differential states of
// the pendulum DAE.
#include <cmath>

#include "scenarios.h"

namespace irkgen_test {
namespace {

struct OrderCase {
  const char* model;
  const char* suffix;  // of the integrators' names after the step count
  const char* method;
  int order;
  int n;  // smallest step count generated for it (tests/CMakeLists.txt)
};

class ConvergenceOrder : public ::testing::TestWithParam<OrderCase> {};

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::fmax(d, std::fabs(a[i] - b[i]));
  return d;
}

TEST_P(ConvergenceOrder, WithinThreeTenthsOfTheory) {
  const OrderCase& c = GetParam();
  const std::string base = std::string(c.model) + "_" + c.method + "_n";
  const RunResult coarse = run(integrator(base + std::to_string(c.n) + c.suffix));
  const RunResult middle = run(integrator(base + std::to_string(2 * c.n) + c.suffix));
  const RunResult fine = run(integrator(base + std::to_string(4 * c.n) + c.suffix));
  const double d1 = max_abs_difference(coarse.x, middle.x);
  const double d2 = max_abs_difference(middle.x, fine.x);
  ASSERT_GT(d2, 1e-13) << "differences at round-off level: the test cannot measure the order";
  const double order = std::log2(d1 / d2);
  RecordProperty("order", std::to_string(order));
  EXPECT_NEAR(order, c.order, 0.3) << c.method << ": differences " << d1 << ", " << d2;
}

const OrderCase kOrders[] = {
    {"smooth", "", "erk1", 1, 40},  {"smooth", "", "erk2", 2, 20},   {"smooth", "", "erk3", 3, 10},
    {"smooth", "", "erk4", 4, 8},   {"smooth", "", "gl2", 2, 16},    {"smooth", "", "gl4", 4, 4},
    {"smooth", "", "gl6", 6, 2},    {"smooth", "", "gl8", 8, 2},     {"smooth", "", "radau1", 1, 40},
    {"smooth", "", "radau3", 3, 8}, {"smooth", "", "radau5", 5, 3},  {"smooth", "", "sdirk2", 2, 16},
    {"smooth", "", "esdirk3", 3, 8}, {"smooth", "", "esdirk4", 4, 4},
};

// Index-1 DAE: the collocation methods keep their order on x (thesis 4.1),
// and so do the stiffly accurate diagonally implicit ones (Hairer & Wanner
// II, VI.1).
const OrderCase kDaeOrders[] = {
    {"pendulum", "_converged", "gl2", 2, 8},      {"pendulum", "_converged", "gl4", 4, 2},
    {"pendulum", "_converged", "gl6", 6, 2},      {"pendulum", "_converged", "gl8", 8, 2},
    {"pendulum", "_converged", "radau1", 1, 16},  {"pendulum", "_converged", "radau3", 3, 4},
    {"pendulum", "_converged", "radau5", 5, 2},   {"pendulum", "_converged", "sdirk2", 2, 16},
    {"pendulum", "_converged", "esdirk3", 3, 8},  {"pendulum", "_converged", "esdirk4", 4, 4},
};

std::string case_name(const ::testing::TestParamInfo<OrderCase>& i) { return std::string(i.param.method); }

INSTANTIATE_TEST_SUITE_P(Methods, ConvergenceOrder, ::testing::ValuesIn(kOrders), case_name);
INSTANTIATE_TEST_SUITE_P(PendulumDae, ConvergenceOrder, ::testing::ValuesIn(kDaeOrders), case_name);

}  // namespace
}  // namespace irkgen_test
