// --hessian: mem->hess = lambda^T d^2(x(T), z(T), y)/dw^2 against central
// differences of the forward sensitivities of the same forward pass
// (tests/CMakeLists.txt pairs each <base>_hessian with <base>, IFT-R with the
// same options), entry (i, j) of the packed lower triangle against both
// (i, j) and (j, i) of the differences, which are not symmetric by
// construction; and adj against lambda^T dx of the partner.
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "scenarios.h"

namespace irkgen_test {
namespace {

using Vector = std::vector<double>;

// The --hessian integrators with a forward partner: <base>_hessian.
std::vector<std::string> hessian_integrators() {
  const std::string suffix = "_hessian";
  std::vector<std::string> names;
  for (const GeneratedIntegrator* g : all_integrators()) {
    const std::string name = g->name;
    if (g->integrate_hessian && !g->single && name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      names.push_back(name);
  }
  return names;
}

// lambda^T d(x, z, y)/dw of the forward partner at w = (x0, u, p), y its
// output group's values at every point.
Vector gradient(const GeneratedIntegrator& f, const Scenario& s, const Vector& lambda) {
  const int nx = f.nx, nz = f.nz, nw = f.nw(), ny = f.output_points * f.output_ny;
  Vector x(static_cast<std::size_t>(nx)), dx(static_cast<std::size_t>(nx * nw)), z(static_cast<std::size_t>(nz + 1)),
      dz(static_cast<std::size_t>(nz * nw + 1)), y(static_cast<std::size_t>(ny + 1)),
      dy(static_cast<std::size_t>(ny * nw + 1));
  EXPECT_EQ(f.integrate_output(0.0, s.x0.data(), s.z0.data(), s.u.data(), s.p.data(), x.data(), dx.data(), z.data(),
                               dz.data(), y.data(), dy.data()),
            0)
      << f.name;
  Vector g(static_cast<std::size_t>(nw), 0.0);
  for (int w = 0; w < nw; ++w)
    for (int i = 0; i < nx + nz + ny; ++i)
      g[static_cast<std::size_t>(w)] +=
          lambda[static_cast<std::size_t>(i)] * (i < nx        ? dx[static_cast<std::size_t>(i * nw + w)]
                                                 : i < nx + nz ? dz[static_cast<std::size_t>((i - nx) * nw + w)]
                                                               : dy[static_cast<std::size_t>((i - nx - nz) * nw + w)]);
  return g;
}

// w_j of the scenario: x0, then u, then p.
double& direction(Scenario& s, int nx, int nu, int j) {
  if (j < nx) return s.x0[static_cast<std::size_t>(j)];
  if (j < nx + nu) return s.u[static_cast<std::size_t>(j - nx)];
  return s.p[static_cast<std::size_t>(j - nx - nu)];
}

struct HessianResult {
  int status = -1;
  Vector adj, hess;
};

HessianResult call(const GeneratedIntegrator& h, const Scenario& s, const Vector& lambda) {
  HessianResult r;
  Vector x(static_cast<std::size_t>(h.nx)), z(static_cast<std::size_t>(h.nz + 1));
  r.adj.assign(static_cast<std::size_t>(h.nw()), 0.0);
  r.hess.assign(static_cast<std::size_t>(h.nw() * (h.nw() + 1) / 2), 0.0);
  r.status = h.integrate_hessian(0.0, s.x0.data(), s.z0.data(), s.u.data(), s.p.data(), lambda.data(), x.data(),
                                 z.data(), r.adj.data(), r.hess.data());
  return r;
}

Vector seed(int n) {
  Vector lambda(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) lambda[static_cast<std::size_t>(i)] = std::sin(1.0 + 2.0 * i);
  return lambda;
}

class Hessian : public ::testing::TestWithParam<std::string> {};

TEST_P(Hessian, IsTheCentralDifferenceOfTheForwardSensitivities) {
  const GeneratedIntegrator& h = integrator(GetParam());
  const std::string name = h.name;
  const GeneratedIntegrator& f = integrator(name.substr(0, name.size() - std::string("_hessian").size()));
  const Scenario s = scenario(h.model);
  const int nx = h.nx, nw = h.nw();
  const Vector lambda = seed(nx + h.nz + h.output_points * h.output_ny);
  const HessianResult r = call(h, s, lambda);
  ASSERT_EQ(r.status, 0) << name;
  const Vector g = gradient(f, s, lambda);
  double g_scale = 0;
  for (double v : g) g_scale = std::fmax(g_scale, std::fabs(v));
  for (int w = 0; w < nw; ++w) EXPECT_NEAR(r.adj[w], g[w], 1e-12 * (1 + g_scale)) << name << " adj[" << w << "]";
  // Column j of the differences: (g(w + e_j eps) - g(w - e_j eps)) / 2 eps.
  std::vector<Vector> fd(static_cast<std::size_t>(nw));
  for (int j = 0; j < nw; ++j) {
    Scenario plus = s, minus = s;
    const double eps = 1e-5 * (1 + std::fabs(direction(plus, nx, h.nu, j)));
    direction(plus, nx, h.nu, j) += eps;
    direction(minus, nx, h.nu, j) -= eps;
    const Vector gp = gradient(f, plus, lambda), gm = gradient(f, minus, lambda);
    for (int i = 0; i < nw; ++i) fd[j].push_back((gp[i] - gm[i]) / (2 * eps));
  }
  double scale = 0, worst = 0;
  for (double v : r.hess) scale = std::fmax(scale, std::fabs(v));
  for (int i = 0, k = 0; i < nw; ++i)
    for (int j = 0; j <= i; ++j, ++k) {
      const double tolerance = 1e-6 * (1 + scale);
      EXPECT_NEAR(r.hess[k], fd[j][i], tolerance) << name << " (" << i << ", " << j << ")";
      EXPECT_NEAR(r.hess[k], fd[i][j], tolerance) << name << " (" << j << ", " << i << ")";
      worst = std::fmax(worst, std::fmax(std::fabs(r.hess[k] - fd[j][i]), std::fabs(r.hess[k] - fd[i][j])));
    }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst / (1 + scale));
  RecordProperty("difference", text);
  // A model whose second derivatives all vanish has hess exactly 0, and the
  // others a nonzero one here (else the differences test nothing).
  if (h.model == std::string("constant_linear"))
    for (double v : r.hess) EXPECT_EQ(v, 0.0) << name;
  else
    EXPECT_GT(scale, 1e-6) << name << ": a zero Hessian";
}

INSTANTIATE_TEST_SUITE_P(Integrators, Hessian, ::testing::ValuesIn(hessian_integrators()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

// Single precision against the double Hessian of the same options: within
// 64 eps_f STEPS of the largest |hess| (the AdjointSingle bound).
TEST(HessianSingle, WithinItsRoundingOfDouble) {
  const GeneratedIntegrator& single = integrator("crane_gl4_n5_newton6_hessian_single");
  const GeneratedIntegrator& twin = integrator("crane_gl4_n5_newton6_hessian");
  const Scenario s = scenario(single.model);
  const Vector lambda = seed(single.nx);
  const HessianResult a = call(single, s, lambda), b = call(twin, s, lambda);
  ASSERT_EQ(a.status, 0);
  ASSERT_EQ(b.status, 0);
  double scale = 0, worst = 0;
  for (std::size_t k = 0; k < b.hess.size(); ++k) {
    scale = std::fmax(scale, std::fabs(b.hess[k]));
    worst = std::fmax(worst, std::fabs(a.hess[k] - b.hess[k]));
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst / scale);
  RecordProperty("relative_difference", text);
  EXPECT_LE(worst, 64 * FLT_EPSILON * single.steps * scale) << worst / scale << " of the scale";
}

}  // namespace
}  // namespace irkgen_test
