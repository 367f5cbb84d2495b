// Thesis Tables 6.3 (Van der Pol) and 6.4 (crane): with the step counts of
// each accuracy row, erk4, gl2, gl4 and gl6 reach that row's accuracy
// (max over states of |x - x_ref| / |x_ref| at t = 0.1, x_ref from CVODES at
// tolerance 1e-13).
#include "scenarios.h"

namespace irkgen_test {
namespace {

struct Row {
  const char* model;
  double accuracy;
  int erk4, gl2, gl4, gl6;  // steps, as printed in the thesis
};

const Row kRows[] = {
    {"vanderpol", 1e-1, 11, 4, 3, 2},  {"vanderpol", 1e-2, 12, 6, 4, 2},  {"vanderpol", 1e-3, 12, 7, 5, 2},
    {"vanderpol", 1e-4, 13, 8, 5, 4},  {"vanderpol", 1e-5, 14, 11, 6, 5}, {"vanderpol", 1e-6, 19, 35, 8, 8},
    {"crane", 1e-1, 4, 4, 2, 2},       {"crane", 1e-2, 6, 10, 3, 2},      {"crane", 1e-3, 8, 30, 4, 3},
    {"crane", 1e-4, 11, 90, 7, 4},     {"crane", 1e-5, 20, 280, 12, 5},   {"crane", 1e-6, 35, 900, 22, 7},
};

// Entries irkgen cannot reproduce, with the steps it needs instead. The test
// also checks that the thesis's count indeed falls short, so a deviation that
// no longer holds is noticed.
struct Deviation {
  const char* model;
  const char* method;
  double accuracy;
  int steps;
  const char* reason;
};

const Deviation kDeviations[] = {
    // hlambda = -15 for the fast mode: Gauss-6's stability function gives
    // R(-15) = -0.205, so two steps leave 4% of the initial transient in y2
    // whatever the Newton iterations do.
    {"vanderpol", "gl6", 1e-2, 4, "A-stable but not L-stable: |R(-15)|^2 = 0.042 of the transient remains"},
    {"vanderpol", "gl6", 1e-3, 4, "A-stable but not L-stable: |R(-15)|^2 = 0.042 of the transient remains"},
    // Classic RK4 is a fixed formula; with 11 steps its error is 1.17e-4.
    {"crane", "erk4", 1e-4, 12, "classic RK4 with 11 steps reaches 1.2e-4"},
};

const Deviation* deviation(const Row& row, const std::string& method) {
  for (const Deviation& d : kDeviations)
    if (row.model == std::string(d.model) && method == d.method && row.accuracy == d.accuracy) return &d;
  return nullptr;
}

class ThesisTable : public ::testing::TestWithParam<Row> {};

TEST_P(ThesisTable, EveryMethodReachesTheRowsAccuracy) {
  const Row& row = GetParam();
  const std::pair<const char*, int> methods[] = {{"erk4", row.erk4}, {"gl2", row.gl2}, {"gl4", row.gl4}, {"gl6", row.gl6}};
  const ReferenceResult ref = reference(integrator(std::string(row.model) + "_gl4_n" + std::to_string(row.gl4)));
  auto error_with = [&](const std::string& method, int steps) {
    const GeneratedIntegrator& g = integrator(std::string(row.model) + "_" + method + "_n" + std::to_string(steps));
    return max_relative_error(run(g).x, ref.x);
  };
  for (const auto& [method, steps] : methods) {
    const double error = error_with(method, steps);
    if (const Deviation* d = deviation(row, method)) {
      EXPECT_GT(error, row.accuracy) << method << ": the deviation (" << d->reason << ") no longer holds";
      EXPECT_LE(error_with(method, d->steps), row.accuracy) << method << " with " << d->steps << " steps";
      continue;
    }
    EXPECT_LE(error, row.accuracy) << method << " with " << steps << " steps";
  }
}

INSTANTIATE_TEST_SUITE_P(Rows, ThesisTable, ::testing::ValuesIn(kRows), [](const ::testing::TestParamInfo<Row>& i) {
  return std::string(i.param.model) + "_1e" + std::to_string(static_cast<int>(std::lround(std::log10(i.param.accuracy))) * -1);
});

}  // namespace
}  // namespace irkgen_test
