// The discrete adjoint (--sens adjoint): lambda^T dx(T)/dw of one backward
// sweep against the forward sensitivities of the same forward pass, for
// random seeds of (x(T), z(T)) and the output group's points (tests/CMakeLists.txt pairs each
// <base>_adjoint with <base>, IFT-R or an explicit method's variational
// equations).
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "adjoint_reference.h"
#include "scenarios.h"

namespace irkgen_test {
namespace {

// The adjoint integrators that have a forward partner: <base>_newton6_adjoint.
std::vector<std::string> adjoint_integrators() {
  const std::string suffix = "_newton6_adjoint";
  std::vector<std::string> names;
  for (const GeneratedIntegrator* g : all_integrators()) {
    const std::string name = g->name;
    if (g->integrate_adjoint && name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      names.push_back(name);
  }
  return names;
}

// The forward partner of <base>_adjoint.
const GeneratedIntegrator& forward_partner(const GeneratedIntegrator& adjoint) {
  const std::string name = adjoint.name;
  const std::string base = name.substr(0, name.size() - std::string("_adjoint").size());
  return integrator(base);
}

class Adjoint : public ::testing::TestWithParam<std::string> {};

TEST_P(Adjoint, IsTheSeedTimesTheForwardSensitivities) {
  const GeneratedIntegrator& a = integrator(GetParam());
  const GeneratedIntegrator& f = forward_partner(a);
  const Scenario s = scenario(a.model);
  // With --error-estimate, STATUS_INACCURATE (6) writes every output too:
  // the adjoint must return what the forward call does, and adj.
  const RunResult forward = run(f, s, 0.0, true);
  constexpr int kStatusInaccurate = 6;
  ASSERT_TRUE(forward.status == 0 || (f.diagnostics().estimate >= 0 && forward.status == kStatusInaccurate))
      << f.name << ": status " << forward.status;
  const int nx = a.nx, nz = a.nz, nw = a.nw(), ny = f.output_points * f.output_ny;
  std::vector<double> y(static_cast<std::size_t>(ny + 1)), dy(static_cast<std::size_t>(ny * nw + 1));
  if (ny > 0) {  // the output group's dy
    std::vector<double> x(static_cast<std::size_t>(nx)), dx(static_cast<std::size_t>(nx * nw)),
        z(static_cast<std::size_t>(nz + 1)), dz(static_cast<std::size_t>(nz * nw + 1));
    ASSERT_EQ(f.integrate_output(0.0, s.x0.data(), s.z0.data(), s.u.data(), s.p.data(), x.data(), dx.data(), z.data(),
                                 dz.data(), y.data(), dy.data()),
              0);
  }
  std::mt19937 rng(20261225);
  std::uniform_real_distribution<double> seed(-1.0, 1.0);
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> lambda(static_cast<std::size_t>(nx + nz + ny)), x(static_cast<std::size_t>(nx)),
        z(static_cast<std::size_t>(nz + 1)), adj(static_cast<std::size_t>(nw));
    for (double& l : lambda) l = seed(rng);
    ASSERT_EQ(a.integrate_adjoint(0.0, s.x0.data(), s.z0.data(), s.u.data(), s.p.data(), lambda.data(), x.data(),
                                  z.data(), adj.data()),
              forward.status)
        << a.name;
    // The same forward pass but for rounding: an explicit method's forward
    // sensitivities evaluate f together with its Jacobian.
    for (int i = 0; i < nx; ++i)
      EXPECT_NEAR(x[i], forward.x[i], 1e-13 * (1 + std::fabs(forward.x[i]))) << a.name << " x[" << i << "]";
    EXPECT_EQ(a.diagnostics().estimate, f.diagnostics().estimate) << a.name << ": --error-estimate's";
    for (int w = 0; w < nw; ++w) {
      // Relative to the sum of the products' sizes: what rounding scales with.
      double expected = 0, scale = 0;
      for (int i = 0; i < nx + nz + ny; ++i) {
        const double d = i < nx        ? forward.dx[static_cast<std::size_t>(i * nw + w)]
                         : i < nx + nz ? forward.dz[static_cast<std::size_t>((i - nx) * nw + w)]
                                       : dy[static_cast<std::size_t>((i - nx - nz) * nw + w)];
        expected += lambda[static_cast<std::size_t>(i)] * d;
        scale += std::fabs(lambda[static_cast<std::size_t>(i)] * d);
      }
      EXPECT_NEAR(adj[w], expected, 1e-12 * std::fmax(scale, 1e-300)) << a.name << " w = " << w;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, Adjoint, ::testing::ValuesIn(adjoint_integrators()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

// Single precision against the double adjoint of the same options: within
// 64 eps_f STEPS of the largest sum_i |lambda_i dx_i/dw_j| (the bound the
// firmware tests' single vectors use, tests/qemu/make_vectors.c.in, with the
// forward sensitivities' scale in place of their condition number).
class AdjointSingle : public ::testing::TestWithParam<std::string> {};

TEST_P(AdjointSingle, WithinItsRoundingOfDouble) {
  const std::string name = GetParam();
  const GeneratedIntegrator& single = integrator(name + "_adjoint_single");
  const GeneratedIntegrator& twin = integrator(name + "_adjoint");
  const RunResult forward = run(integrator(name), scenario(single.model));
  const Scenario s = scenario(single.model);
  const int nx = single.nx, nz = single.nz, nw = single.nw();
  std::vector<double> lambda(static_cast<std::size_t>(nx + nz)), x(static_cast<std::size_t>(nx)),
      z(static_cast<std::size_t>(nz + 1)), adj_single(static_cast<std::size_t>(nw)), adj_double(adj_single);
  for (std::size_t i = 0; i < lambda.size(); ++i) lambda[i] = std::cos(1.0 + static_cast<double>(i));
  ASSERT_EQ(single.integrate_adjoint(0.0, s.x0.data(), s.z0.data(), s.u.data(), s.p.data(), lambda.data(), x.data(),
                                     z.data(), adj_single.data()),
            0);
  ASSERT_EQ(twin.integrate_adjoint(0.0, s.x0.data(), s.z0.data(), s.u.data(), s.p.data(), lambda.data(), x.data(),
                                   z.data(), adj_double.data()),
            0);
  double scale = 0, worst = 0;
  for (int w = 0; w < nw; ++w) {
    double sum = 0;
    for (int i = 0; i < nx + nz; ++i)
      sum += std::fabs(lambda[static_cast<std::size_t>(i)] *
                       (i < nx ? forward.dx[static_cast<std::size_t>(i * nw + w)]
                               : forward.dz[static_cast<std::size_t>((i - nx) * nw + w)]));
    scale = std::fmax(scale, sum);
    worst = std::fmax(worst, std::fabs(adj_single[static_cast<std::size_t>(w)] - adj_double[static_cast<std::size_t>(w)]));
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst / scale);
  RecordProperty("relative_difference", text);
  EXPECT_LE(worst, 64 * FLT_EPSILON * single.steps * scale) << name << ": " << worst / scale << " of the scale";
}

INSTANTIATE_TEST_SUITE_P(Integrators, AdjointSingle,
                         ::testing::Values("crane_gl4_n5_newton6", "crane_erk4_n5_newton6",
                                           "pendulum_radau5_n5_newton6"),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

// The discrete adjoint against the continuous one (CVODEA at 1e-12) at N, 2N
// and 4N steps over 1 s: the errors fall at the method's order, within 0.5
// (from 2N to 4N).
struct AdjointOrder {
  const char* model;
  const char* method;
  int order;
  int n;  // the smallest step count generated (tests/CMakeLists.txt)
};

class AdjointConvergence : public ::testing::TestWithParam<AdjointOrder> {};

TEST_P(AdjointConvergence, ToCvodesAdjointAtTheMethodsOrder) {
  const AdjointOrder& c = GetParam();
  const std::string base = std::string(c.model) + "_" + c.method + "_n";
  const Scenario s = scenario(c.model);
  const GeneratedIntegrator& first = integrator(base + std::to_string(c.n) + "_h1_adjoint");
  std::vector<double> seed(static_cast<std::size_t>(first.nx));
  for (std::size_t i = 0; i < seed.size(); ++i) seed[i] = std::sin(1.0 + static_cast<double>(i));
  const AdjointReferenceResult ref = cvodes_adjoint(first.problem(), 0.0, first.horizon, s.x0, s.u, s.p, seed);
  double scale = 0;
  for (double a : ref.adj) scale = std::fmax(scale, std::fabs(a));
  std::vector<double> errors;
  for (int n : {c.n, 2 * c.n, 4 * c.n}) {
    const GeneratedIntegrator& g = integrator(base + std::to_string(n) + "_h1_adjoint");
    std::vector<double> x(static_cast<std::size_t>(g.nx)), adj(static_cast<std::size_t>(g.nw()));
    std::vector<double> z(1);
    ASSERT_EQ(g.integrate_adjoint(0.0, s.x0.data(), nullptr, s.u.data(), s.p.data(), seed.data(), x.data(), z.data(),
                                  adj.data()),
              0)
        << g.name;
    double e = 0;
    for (std::size_t w = 0; w < adj.size(); ++w) e = std::fmax(e, std::fabs(adj[w] - ref.adj[w]) / scale);
    errors.push_back(e);
  }
  ASSERT_GT(errors.back(), 1e-9) << "errors near the reference's accuracy: the test cannot measure the order";
  const double order = std::log2(errors[1] / errors[2]);
  RecordProperty("order", std::to_string(order));
  EXPECT_NEAR(order, c.order, 0.5) << c.method << ": relative errors " << errors[0] << ", " << errors[1] << ", "
                                   << errors[2];
}

INSTANTIATE_TEST_SUITE_P(Methods, AdjointConvergence,
                         ::testing::Values(AdjointOrder{"crane", "gl4", 4, 4}, AdjointOrder{"crane", "esdirk4", 4, 16},
                                           AdjointOrder{"chain", "gl4", 4, 4}, AdjointOrder{"chain", "radau3", 3, 4}),
                         [](const ::testing::TestParamInfo<AdjointOrder>& i) {
                           return std::string(i.param.model) + "_" + i.param.method;
                         });

}  // namespace
}  // namespace irkgen_test
