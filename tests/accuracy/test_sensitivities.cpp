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
                                           "smooth_gl6_n6_warm_newton6", "powerkite_gl4_n2_newton6",
                                           "crane_gl4_n5_rhs_newton6", "crane_esdirk4_n5_newton6",
                                           "vanderpol_esdirk3_n10_newton6", "smooth_sdirk2_n6_newton6",
                                           // directions solved in loops (EmitContext::loops_over_directions)
                                           "chain_gl4_n4_newton6"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

class Cvodes : public ::testing::TestWithParam<const char*> {};

TEST_P(Cvodes, ForwardSensitivitiesAgreeForSmallSteps) {
  const GeneratedIntegrator& g = integrator(GetParam());
  const ReferenceResult ref = reference(g, true, 1e-12);
  expect_close(run(g).dx, ref.dx, g.nx, g.nw(), 1e-6, g.name);
}

INSTANTIATE_TEST_SUITE_P(Integrators, Cvodes, ::testing::Values("crane_gl4_n100", "smooth_gl8_n4", "smooth_radau5_n12"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

// The sensitivity schemes of thesis chapter 3 against the generated
// integrator's own central differences. FD differentiates with a perturbation
// of sqrt(eps), so it is accurate to about sqrt(eps) only (thesis 3.2.1).
struct SchemeCase {
  const char* integrator;
  double tolerance;
};

class SensitivityScheme : public ::testing::TestWithParam<SchemeCase> {};

TEST_P(SensitivityScheme, AgreesWithCentralDifferences) {
  const GeneratedIntegrator& g = integrator(GetParam().integrator);
  const Scenario s = scenario(g.model);
  const RunResult r = run(g, s), fd = central_differences(g, s);
  expect_close(r.dx, fd.dx, g.nx, g.nw(), GetParam().tolerance, g.name);
  if (g.nz > 0) expect_close(r.dz, fd.dz, g.nz, g.nw(), GetParam().tolerance, g.name);
}

INSTANTIATE_TEST_SUITE_P(Schemes, SensitivityScheme,
                         ::testing::Values(SchemeCase{"crane_gl4_n5_newton6_ift", 1e-6},
                                           SchemeCase{"crane_gl4_n5_newton6_ind_ad", 1e-6},
                                           SchemeCase{"crane_gl4_n5_newton6_fd", 1e-4},
                                           SchemeCase{"pendulum_radau5_n5_newton6_ift", 1e-6},
                                           SchemeCase{"pendulum_radau5_n5_newton6_ind_ad", 1e-6},
                                           SchemeCase{"pendulum_radau5_n5_newton6_fd", 1e-4},
                                           SchemeCase{"odd_chain_gl4_n4_newton6", 1e-6},
                                           SchemeCase{"crane_esdirk4_n5_newton6_ind_ad", 1e-6},
                                           SchemeCase{"crane_esdirk4_n5_newton6_fd", 1e-4},
                                           SchemeCase{"pendulum_esdirk4_n5_newton6_ind_ad", 1e-6},
                                           SchemeCase{"pendulum_esdirk4_n5_newton6_fd", 1e-4}),
                         [](const ::testing::TestParamInfo<SchemeCase>& i) { return std::string(i.param.integrator); });

// Max relative difference of two dx, entries below 1e-3 of their row's
// largest counted at that scale (as expect_close does).
double max_relative_difference(const std::vector<double>& a, const std::vector<double>& b, int n, int nw) {
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    double row = 0;
    for (int w = 0; w < nw; ++w) row = std::fmax(row, std::fabs(b[static_cast<std::size_t>(i * nw + w)]));
    for (int w = 0; w < nw; ++w) {
      const std::size_t k = static_cast<std::size_t>(i * nw + w);
      worst = std::fmax(worst, std::fabs(a[k] - b[k]) / std::fmax(std::fabs(b[k]), 1e-3 * row));
    }
  }
  return worst;
}

// Every scheme but IFT-R runs the same Newton iterations (M at each step's
// initial guess), so the states agree; IND-AD's iterations on dK/dw contract
// to the IFT solution like Newton's (thesis 3.2.2), FD stays at about sqrt(eps).
TEST(SensitivityScheme, IndAdConvergesToIftAndFdStaysNearIt) {
  const GeneratedIntegrator& ift2 = integrator("crane_gl4_n5_ift");
  const GeneratedIntegrator& ift6 = integrator("crane_gl4_n5_newton6_ift");
  const RunResult a2 = run(integrator("crane_gl4_n5_ind_ad")), i2 = run(ift2);
  const RunResult a6 = run(integrator("crane_gl4_n5_newton6_ind_ad")), i6 = run(ift6);
  const RunResult f6 = run(integrator("crane_gl4_n5_newton6_fd"));
  for (std::size_t r = 0; r < i6.x.size(); ++r) {
    EXPECT_NEAR(a2.x[r], i2.x[r], 1e-14);
    EXPECT_NEAR(a6.x[r], i6.x[r], 1e-14);
    EXPECT_NEAR(f6.x[r], i6.x[r], 1e-14);
  }
  const int nx = ift2.nx, nw = ift2.nw();
  const double after2 = max_relative_difference(a2.dx, i2.dx, nx, nw);
  const double after6 = max_relative_difference(a6.dx, i6.dx, nx, nw);
  EXPECT_LT(after6, 1e-12);
  EXPECT_LT(after6, 1e-3 * after2) << "2 iterations: " << after2 << ", 6: " << after6;
  EXPECT_LT(max_relative_difference(f6.dx, i6.dx, nx, nw), 1e-4);
}

// A DIRK without the IFT schemes evaluates df/dx once per Newton matrix and
// factorises one stage block for all (NewtonStructure::one_jacobian): a
// different M, the same converged stages, so the states agree with IFT-R's
// to what 6 iterations leave (the crane: rounding; the pendulum's stages,
// 0.2 s long, converge linearly with the last stage's df: 1e-10).
TEST(SensitivityScheme, DirkWithOneJacobianReachesTheSameStates) {
  for (const char* model : {"crane", "pendulum"}) {
    const RunResult iftr = run(integrator(std::string(model) + "_esdirk4_n5_newton6"));
    for (const char* scheme : {"none", "ind_ad", "fd"}) {
      const RunResult r = run(integrator(std::string(model) + "_esdirk4_n5_newton6_" + scheme));
      for (std::size_t i = 0; i < iftr.x.size(); ++i)
        EXPECT_NEAR(r.x[i], iftr.x[i], 1e-9 * std::fmax(1, std::fabs(iftr.x[i]))) << model << " " << scheme << " " << i;
      for (std::size_t i = 0; i < iftr.z.size(); ++i)
        EXPECT_NEAR(r.z[i], iftr.z[i], 1e-9 * std::fmax(1, std::fabs(iftr.z[i]))) << model << " " << scheme;
    }
  }
}

}  // namespace
}  // namespace irkgen_test
