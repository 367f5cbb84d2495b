// Index-1 DAEs (thesis chapter 4): agreement with IDAS, consistency of the
// algebraic states after every call, sensitivities of x and z against
// central differences and IDAS, single precision and the status codes.
#include <cmath>
#include <cstdio>

#include "scenarios.h"

namespace irkgen_test {
namespace {

// max_i |a_i - b_i| / (|b_i| + 1): relative for large entries, absolute near 0.
double max_error(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::fmax(worst, std::fabs(a[i] - b[i]) / (std::fabs(b[i]) + 1));
  return worst;
}

// max_i |g_i| / scale_i over the algebraic equations, which the test models
// put last, at (t, x, z) of a call's end, evaluated in double with `model`'s
// residual. The scale of g_i is the size of its terms to first order,
// sum_j |dg_i/dy_j| |y_j| over y = (x, z, u, p), and at least 1.
double algebraic_residual(const GeneratedIntegrator& model, double t, const RunResult& r, const Scenario& s) {
  const int ny = model.nx + model.nz, nv = 2 * model.nx + model.nz + model.nu + model.np;
  std::vector<double> res(static_cast<std::size_t>(ny)), jac(static_cast<std::size_t>(ny * nv));
  std::vector<double> xdot(static_cast<std::size_t>(model.nx), 0.0);
  model.residual(t, xdot.data(), r.x.data(), r.z.data(), s.u.data(), s.p.data(), res.data());
  model.residual_jacobian(t, xdot.data(), r.x.data(), r.z.data(), s.u.data(), s.p.data(), jac.data());
  std::vector<double> v = xdot;  // the Jacobian's columns (xdot, x, z, u, p)
  for (const auto* part : {&r.x, &r.z, &s.u, &s.p}) v.insert(v.end(), part->begin(), part->end());
  double worst = 0;
  for (int i = model.nx; i < ny; ++i) {
    double scale = 1;
    for (int j = 0; j < nv; ++j) scale += std::fabs(jac[static_cast<std::size_t>(i * nv + j)] * v[static_cast<std::size_t>(j)]);
    worst = std::fmax(worst, std::fabs(res[static_cast<std::size_t>(i)]) / scale);
  }
  return worst;
}

struct IdasCase {
  const char* name;
  double tol;  // on max_error of x and z, from the method's error at that step size
};

class Idas : public ::testing::TestWithParam<IdasCase> {};

TEST_P(Idas, StatesAgree) {
  const GeneratedIntegrator& g = integrator(GetParam().name);
  const DaeReferenceResult ref = dae_reference(g);
  const RunResult r = run(g);
  char error[32];
  std::snprintf(error, sizeof error, "%.2e", max_error(r.x, ref.x));
  RecordProperty("x_error", error);
  EXPECT_LE(max_error(r.x, ref.x), GetParam().tol) << g.name;
  EXPECT_LE(max_error(r.z, ref.z), GetParam().tol) << g.name;
}

INSTANTIATE_TEST_SUITE_P(Integrators, Idas,
                         ::testing::Values(IdasCase{"pendulum_gl4_n50_newton6", 1e-8}, IdasCase{"pendulum_gl6_n10_newton6", 1e-8},
                                           IdasCase{"pendulum_radau5_n50_newton6", 1e-8},
                                           IdasCase{"mass_matrix_gl4_n20_newton6", 1e-7},
                                           IdasCase{"mass_matrix_radau3_n40_newton6", 1e-6},
                                           IdasCase{"fully_implicit_gl4_n20_newton6", 1e-7},
                                           IdasCase{"fully_implicit_radau5_n20_newton6", 1e-7},
                                           IdasCase{"kite_dae_gl4_n100_newton6", 1e-6},
                                           IdasCase{"kite_dae_radau5_n100_newton6", 1e-6},
                                           IdasCase{"pendulum_esdirk4_n50_newton6", 1e-6},
                                           IdasCase{"kite_dae_esdirk4_n100_newton6", 1e-5}),
                         [](const ::testing::TestParamInfo<IdasCase>& i) { return std::string(i.param.name); });

// An MPC-like chain of calls, each starting from the previous call's end:
// |g| after every call below 100 unit round-offs times the scale of g's terms.
struct ResidualCase {
  const char* name;
  const char* double_model;  // whose residual evaluates g in double
  double unit_roundoff;
};

class Consistency : public ::testing::TestWithParam<ResidualCase> {};

TEST_P(Consistency, AlgebraicResidualAfterEveryCall) {
  const ResidualCase& c = GetParam();
  const GeneratedIntegrator& g = integrator(c.name);
  Scenario s = scenario(g.model);
  for (int call = 0; call < 10; ++call) {
    const double t0 = call * g.horizon;
    const RunResult r = run(g, s, t0);
    const double residual = algebraic_residual(integrator(c.double_model), t0 + g.horizon, r, s);
    EXPECT_LE(residual, 100 * c.unit_roundoff) << g.name << ", call " << call;
    s.x0 = r.x;
    s.z0 = r.z;
  }
}

// Gauss: one Newton iteration from the prediction (the default); Radau IIA:
// z = Z_s, as consistent as the stage Newton iterations, so eight of them.
// Single precision: the same bound with float's unit round-off.
INSTANTIATE_TEST_SUITE_P(Integrators, Consistency,
                         ::testing::Values(ResidualCase{"pendulum_gl4_n10", "pendulum_gl4_n10", 0x1p-53},
                                           ResidualCase{"pendulum_gl4_n10_nosens", "pendulum_gl4_n10", 0x1p-53},
                                           ResidualCase{"pendulum_radau5_n10_newton8", "pendulum_gl4_n10", 0x1p-53},
                                           ResidualCase{"kite_dae_gl4_n100", "kite_dae_gl4_n100", 0x1p-53},
                                           ResidualCase{"pendulum_gl4_n10_single", "pendulum_gl4_n10", 0x1p-24}),
                         [](const ::testing::TestParamInfo<ResidualCase>& i) { return std::string(i.param.name); });

class DaeFiniteDifferences : public ::testing::TestWithParam<const char*> {};

TEST_P(DaeFiniteDifferences, AgreeToOneInAMillion) {
  const GeneratedIntegrator& g = integrator(GetParam());
  const Scenario s = scenario(g.model);
  const RunResult r = run(g, s), fd = central_differences(g, s);
  expect_close(r.dx, fd.dx, g.nx, g.nw(), 1e-6, std::string(g.name) + " dx");
  expect_close(r.dz, fd.dz, g.nz, g.nw(), 1e-6, std::string(g.name) + " dz");
}

INSTANTIATE_TEST_SUITE_P(Integrators, DaeFiniteDifferences,
                         ::testing::Values("pendulum_gl4_n5_newton6", "pendulum_gl6_n5_newton6",
                                           "pendulum_radau5_n5_newton6", "mass_matrix_gl4_n5_newton6",
                                           "mass_matrix_radau3_n5_newton6", "fully_implicit_gl4_n5_newton6",
                                           "fully_implicit_radau5_n5_newton6", "kite_dae_gl4_n20_newton6",
                                           "kite_dae_gl4_n20_rhs_newton6",
                                           "kite_dae_radau5_n20_newton6", "pendulum_esdirk4_n5_newton6",
                                           "kite_dae_esdirk4_n20_newton6"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

class IdasSensitivities : public ::testing::TestWithParam<const char*> {};

TEST_P(IdasSensitivities, AgreeForSmallSteps) {
  const GeneratedIntegrator& g = integrator(GetParam());
  const DaeReferenceResult ref = dae_reference(g, true);
  const RunResult r = run(g);
  expect_close(r.dx, ref.dx, g.nx, g.nw(), 1e-6, std::string(g.name) + " dx");
  expect_close(r.dz, ref.dz, g.nz, g.nw(), 1e-6, std::string(g.name) + " dz");
}

INSTANTIATE_TEST_SUITE_P(Integrators, IdasSensitivities,
                         ::testing::Values("pendulum_gl4_n50_newton6", "pendulum_radau5_n50_newton6",
                                           "mass_matrix_gl4_n20_newton6", "fully_implicit_gl4_n20_newton6",
                                           "kite_dae_gl4_n100_newton6", "pendulum_esdirk4_n50_newton6"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

TEST(DaeSinglePrecision, AgreesWithDoubleToOneInTenThousand) {
  const RunResult single = run(integrator("pendulum_gl4_n10_single"));
  const RunResult dbl = run(integrator("pendulum_gl4_n10"));
  EXPECT_LE(max_error(single.x, dbl.x), 1e-4);
  EXPECT_LE(max_error(single.z, dbl.z), 1e-4);
}

TEST(DaeStatus, UnsolvableAlgebraicEquationIsInconsistent) {
  const GeneratedIntegrator& g = integrator("no_consistent_z_gl2_n1");
  const RunResult r = run(g, scenario(g.model), 0.0, true);
  EXPECT_EQ(r.status, 3) << "STATUS_INCONSISTENT";
  EXPECT_EQ(r.x, std::vector<double>(1, 0.0)) << "outputs must stay untouched";
}

TEST(DaeStatus, NonFiniteGuessIsReported) {
  const GeneratedIntegrator& g = integrator("pendulum_gl4_n10");
  Scenario s = scenario(g.model);
  s.z0[3] = std::nan("");
  EXPECT_EQ(run(g, s, 0.0, true).status, 4) << "STATUS_BAD_INPUT";
  s = scenario(g.model);
  s.x0[0] = INFINITY;
  EXPECT_EQ(run(g, s, 0.0, true).status, 4) << "STATUS_BAD_INPUT";
}

TEST(DaeStatus, GuessFarFromConsistentStillConverges) {
  // z0 = 0 instead of the thesis's guesses: five Newton iterations suffice.
  const GeneratedIntegrator& g = integrator("pendulum_gl4_n50");
  Scenario s = scenario(g.model);
  const RunResult reference_run = run(g, s);
  s.z0.assign(s.z0.size(), 0.0);
  const RunResult r = run(g, s);
  EXPECT_LE(max_error(r.x, reference_run.x), 1e-12);
}

}  // namespace
}  // namespace irkgen_test
