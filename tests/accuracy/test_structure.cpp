// --structure eliminate against --structure none (codegen/linalg/newton_blocks.h):
// eliminating the constant rows changes only the order of the operations of
// each linear solve, so states, algebraic states and sensitivities agree to
// rounding (issue 14's bar: 1e-11 relative), for every shipped model and
// implicit method.
#include <cmath>
#include <string>

#include "scenarios.h"

namespace irkgen_test {
namespace {

constexpr double kTolerance = 1e-11;

class Structure : public ::testing::TestWithParam<std::string> {};

TEST_P(Structure, EliminationAgreesWithTheWholeBlocks) {
  const std::string name = GetParam();
  const GeneratedIntegrator& eliminated = integrator(name + "_eliminate");
  const GeneratedIntegrator& whole = integrator(name + "_none");
  const RunResult a = run(eliminated), b = run(whole);
  for (int r = 0; r < whole.nx; ++r)
    EXPECT_NEAR(a.x[r], b.x[r], kTolerance * std::fabs(b.x[r]) + 1e-300) << name << ": x[" << r << "]";
  for (int r = 0; r < whole.nz; ++r)
    EXPECT_NEAR(a.z[r], b.z[r], kTolerance * std::fabs(b.z[r]) + 1e-300) << name << ": z[" << r << "]";
  expect_close(a.dx, b.dx, whole.nx, whole.nw(), kTolerance, name + " dx");
  if (whole.nz > 0) expect_close(a.dz, b.dz, whole.nz, whole.nw(), kTolerance, name + " dz");
}

std::vector<std::string> configurations() {
  std::vector<std::string> names;
  for (const char* model : {"crane", "vanderpol", "powerkite", "chain", "quadrotor", "pendulum", "kite_dae"})
    for (const char* method : {"gl2", "gl4", "gl6", "radau5"})
      names.push_back(std::string(model) + "_" + method + "_n4");
  names.push_back("odd_chain_gl4_n4");  // an odd number of directions in a loop of paired solves
  return names;
}

INSTANTIATE_TEST_SUITE_P(ShippedModels, Structure, ::testing::ValuesIn(configurations()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace irkgen_test
