// Sensitivities d x(T) / d (x0, u, p): against central differences of the
// generated integrator itself, and against CVODES forward sensitivities.
#include <cmath>

#include "scenarios.h"

namespace irkgen_test {
namespace {

class FiniteDifferences : public ::testing::TestWithParam<const char*> {};

TEST_P(FiniteDifferences, AgreeToOneInAMillion) {
  const GeneratedIntegrator& g = integrator(GetParam());
  const Scenario s = scenario(g.model);
  expect_close(run(g, s).dx, central_differences(g, s).dx, g.nx, g.nw(), 1e-6, g.name);
}

INSTANTIATE_TEST_SUITE_P(Integrators, FiniteDifferences,
                         ::testing::Values("crane_erk4_n5_newton6", "crane_gl4_n5_newton6",
                                           "crane_radau5_n5_newton6", "vanderpol_radau3_n10_newton6",
                                           "smooth_gl4_n6_newton6", "smooth_erk3_n20_newton6",
                                           "smooth_gl6_n6_warm_newton6", "powerkite_gl4_n2_newton6"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

class Cvodes : public ::testing::TestWithParam<const char*> {};

TEST_P(Cvodes, ForwardSensitivitiesAgreeForSmallSteps) {
  const GeneratedIntegrator& g = integrator(GetParam());
  const ReferenceResult ref = reference(g, true, 1e-12);
  expect_close(run(g).dx, ref.dx, g.nx, g.nw(), 1e-6, g.name);
}

INSTANTIATE_TEST_SUITE_P(Integrators, Cvodes, ::testing::Values("crane_gl4_n100", "smooth_gl8_n4", "smooth_radau5_n12"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

}  // namespace
}  // namespace irkgen_test
