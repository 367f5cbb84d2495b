// Sensitivities d x(T) / d (x0, u, p): against central differences of the
// generated integrator itself, and against CVODES forward sensitivities.
#include <cmath>

#include "scenarios.h"

namespace irkgen_test {
namespace {

// Central differences of the generated integrator in every direction w.
std::vector<double> central_differences(const GeneratedIntegrator& g, const Scenario& s) {
  const int nx = g.nx, nw = g.nw();
  std::vector<double> fd(static_cast<std::size_t>(nx * nw));
  for (int w = 0; w < nw; ++w) {
    Scenario plus = s, minus = s;
    std::vector<double>* vp = w < nx ? &plus.x0 : w < nx + g.nu ? &plus.u : &plus.p;
    std::vector<double>* vm = w < nx ? &minus.x0 : w < nx + g.nu ? &minus.u : &minus.p;
    const std::size_t j = static_cast<std::size_t>(w < nx ? w : w < nx + g.nu ? w - nx : w - nx - g.nu);
    const double h = 1e-5 * std::fmax(1.0, std::fabs((*vp)[j]));
    (*vp)[j] += h;
    (*vm)[j] -= h;
    const RunResult rp = run(g, plus), rm = run(g, minus);
    for (int i = 0; i < nx; ++i)
      fd[static_cast<std::size_t>(i * nw + w)] = (rp.x[static_cast<std::size_t>(i)] - rm.x[static_cast<std::size_t>(i)]) / (2 * h);
  }
  return fd;
}

// |a - b| <= tol * scale per entry, with the scale of an entry the larger of
// its own magnitude and a thousandth of its row's largest entry (entries that
// are zero by structure are compared at the row's scale).
void expect_close(const std::vector<double>& a, const std::vector<double>& b, int nx, int nw, double tol,
                  const std::string& what) {
  for (int i = 0; i < nx; ++i) {
    double row = 0;
    for (int w = 0; w < nw; ++w) row = std::fmax(row, std::fabs(b[static_cast<std::size_t>(i * nw + w)]));
    for (int w = 0; w < nw; ++w) {
      const std::size_t k = static_cast<std::size_t>(i * nw + w);
      const double scale = std::fmax(std::fabs(b[k]), 1e-3 * row);
      EXPECT_LE(std::fabs(a[k] - b[k]), tol * scale) << what << ": d x" << i << " / d w" << w << " = " << a[k]
                                                     << ", expected " << b[k];
    }
  }
}

class FiniteDifferences : public ::testing::TestWithParam<const char*> {};

TEST_P(FiniteDifferences, AgreeToOneInAMillion) {
  const GeneratedIntegrator& g = integrator(GetParam());
  const Scenario s = scenario(g.model);
  expect_close(run(g, s).dx, central_differences(g, s), g.nx, g.nw(), 1e-6, g.name);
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
