// Empirical convergence orders of the generated code: for step counts N, 2N,
// 4N the order estimate is log2(|x_N - x_2N| / |x_2N - x_4N|), which needs no
// reference solution. Each method must come within 0.3 of its order.
#include <cmath>

#include "scenarios.h"

namespace irkgen_test {
namespace {

struct OrderCase {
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
  const std::string base = std::string("smooth_") + c.method + "_n";
  const RunResult coarse = run(integrator(base + std::to_string(c.n)));
  const RunResult middle = run(integrator(base + std::to_string(2 * c.n)));
  const RunResult fine = run(integrator(base + std::to_string(4 * c.n)));
  const double d1 = max_abs_difference(coarse.x, middle.x);
  const double d2 = max_abs_difference(middle.x, fine.x);
  ASSERT_GT(d2, 1e-13) << "differences at round-off level: the test cannot measure the order";
  const double order = std::log2(d1 / d2);
  RecordProperty("order", std::to_string(order));
  EXPECT_NEAR(order, c.order, 0.3) << c.method << ": differences " << d1 << ", " << d2;
}

const OrderCase kOrders[] = {
    {"erk1", 1, 40}, {"erk2", 2, 20}, {"erk3", 3, 10}, {"erk4", 4, 8},   {"gl2", 2, 16},    {"gl4", 4, 4},
    {"gl6", 6, 2},   {"gl8", 8, 2},   {"radau1", 1, 40}, {"radau3", 3, 8}, {"radau5", 5, 3},
};

INSTANTIATE_TEST_SUITE_P(Methods, ConvergenceOrder, ::testing::ValuesIn(kOrders),
                         [](const ::testing::TestParamInfo<OrderCase>& i) { return std::string(i.param.method); });

}  // namespace
}  // namespace irkgen_test
