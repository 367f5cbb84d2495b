// Model-level checks: the kite transcription against the published f(x0, u0),
// the kite against CVODES, single against double precision, and --sens none.
#include <cmath>
#include <utility>

#include "scenarios.h"

namespace irkgen_test {
namespace {

TEST(Powerkite, RightHandSideMatchesPublishedValues) {
  // f(x0, u0) as given in shared/models-data/powerkite.txt (9 digits).
  const double expected[] = {1.87989775e+00, -1.43107908e-02, -3.24438762e-02, 1.58624620e+00, 1.08231420e-04,
                             -5.64306619e-03, 1.06661822e-02,  1.49024926e-02,  2.22924009e-15, -4.05502556e+00};
  const GeneratedIntegrator& g = integrator("powerkite_gl4_n2");
  const Scenario s = scenario("powerkite");
  std::vector<double> f(10);
  g.rhs(0.0, s.x0.data(), s.u.data(), s.p.data(), f.data());
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(f[i], expected[i], 1e-8 * std::fabs(expected[i])) << "f[" << i << "]";
}

TEST(Powerkite, ConvergesToCvodesAtFourthOrder) {
  // At 2 steps the collocation solution, iterated to NEWTON_TOL, is 1.3e-4
  // off; from 4 steps on within 1e-4.
  const ReferenceResult ref = reference(integrator("powerkite_gl4_n2"));
  double previous = 0;
  for (int n : {2, 4, 8}) {
    const GeneratedIntegrator& g = integrator("powerkite_gl4_n" + std::to_string(n));
    const double error = max_relative_error(run(g).x, ref.x);
    if (n > 2) {
      EXPECT_GT(previous / error, 8.0) << "halving h gains less than 2^3 at n = " << n;
      EXPECT_LT(error, 1e-4) << g.name;
    }
    EXPECT_LT(error, 2e-4) << g.name;
    previous = error;
  }
}

TEST(SinglePrecision, CraneAgreesWithDoubleToOneInTenThousand) {
  for (const auto& [single_name, double_name] : {std::pair{"crane_gl4_n4_single", "crane_gl4_n4"},
                                                 std::pair{"crane_esdirk4_n4_single", "crane_esdirk4_n4_double"}}) {
    const RunResult single = run(integrator(single_name));
    const RunResult dbl = run(integrator(double_name));
    EXPECT_LE(max_relative_error(single.x, dbl.x), 1e-4) << single_name;
    double scale = 0;
    for (double v : dbl.dx) scale = std::fmax(scale, std::fabs(v));
    for (std::size_t k = 0; k < dbl.dx.size(); ++k)
      EXPECT_NEAR(single.dx[k], dbl.dx[k], 1e-4 * scale) << single_name << " dx[" << k << "]";
  }
}

TEST(NoSensitivities, SameStatesAsIftR) {
  // --sens none refactorises at each step's initial guess (Alg. 2.4) instead
  // of reusing the converged one, so the results differ only by the Newton
  // error, far below the discretisation error.
  const RunResult none = run(integrator("crane_gl4_n4_nosens"));
  const RunResult iftr = run(integrator("crane_gl4_n4"));
  const ReferenceResult ref = reference(integrator("crane_gl4_n4"));
  const double discretisation = max_relative_error(iftr.x, ref.x);
  EXPECT_LE(max_relative_error(none.x, iftr.x), 0.1 * discretisation);
}

TEST(Chain, ArrayModelGivesTheScalarModelsResultsBitForBit) {
  // models/chain.irk (arrays, loops, sum) for N = 4 and tests/models/chain4_scalar.irk,
  // the same statements written out in the order the loops unroll.
  const RunResult array = run(integrator("chain_gl4_n4"));
  const RunResult scalar = run(integrator("chain4_scalar_gl4_n4"));
  ASSERT_EQ(array.status, 0);
  ASSERT_EQ(array.x.size(), 15u);
  EXPECT_EQ(array.x, scalar.x);
  EXPECT_EQ(array.dx, scalar.dx);
}

TEST(Chain, ConvergesToCvodesAtFourthOrder) {
  // Errors relative to the largest state (the lateral coordinates start at
  // 0): halving h gains about 2^4, and 16 steps over 0.1 s reach 1e-7.
  const ReferenceResult ref = reference(integrator("chain_gl4_n4_newton6"));
  double scale = 0;
  for (double v : ref.x) scale = std::fmax(scale, std::fabs(v));
  double previous = 0, error = 0;
  for (int n : {4, 8, 16}) {
    const RunResult r = run(integrator("chain_gl4_n" + std::to_string(n) + "_newton6"));
    error = 0;
    for (std::size_t i = 0; i < r.x.size(); ++i) error = std::fmax(error, std::fabs(r.x[i] - ref.x[i]) / scale);
    if (n > 4) {
      EXPECT_GT(previous / error, 8.0) << "halving h gains less than 2^3 at n = " << n;
    }
    previous = error;
  }
  EXPECT_LT(error, 1e-7);
}

constexpr int kStatusSingular = 1, kStatusNonfinite = 2, kStatusBadInput = 4, kStatusNewton = 5;

// Runs g on fresh outputs holding 7.0 and checks that a failure leaves them so.
int run_expecting_unchanged_on_failure(const GeneratedIntegrator& g, double t0, const Scenario& s) {
  std::vector<double> x(static_cast<std::size_t>(g.nx), 7.0), dx(static_cast<std::size_t>(g.nx * g.nw()), 7.0);
  std::vector<double> z(static_cast<std::size_t>(g.nz + 1), 7.0), dz(static_cast<std::size_t>(g.nz * g.nw() + 1), 7.0);
  const int status =
      g.integrate_dae(t0, s.x0.data(), s.z0.data(), s.u.data(), s.p.data(), x.data(), dx.data(), z.data(), dz.data());
  if (status != 0) {
    for (const std::vector<double>* out : {&x, &dx, &z, &dz})
      for (double v : *out) EXPECT_EQ(v, 7.0) << g.name << ": outputs must be left unchanged on failure";
  }
  return status;
}

TEST(Status, NonFiniteInputIsReportedBeforeAnythingIsComputed) {
  const GeneratedIntegrator& crane = integrator("crane_gl4_n4");
  Scenario s = scenario("crane");
  s.x0[2] = NAN;
  EXPECT_EQ(run_expecting_unchanged_on_failure(crane, 0.0, s), kStatusBadInput);
  s = scenario("crane");
  s.u[1] = -INFINITY;
  EXPECT_EQ(run_expecting_unchanged_on_failure(crane, 0.0, s), kStatusBadInput);
  EXPECT_EQ(run_expecting_unchanged_on_failure(crane, NAN, scenario("crane")), kStatusBadInput);
  s = scenario("pendulum");
  s.z0[3] = NAN;  // only a guess, but a NaN guess is a broken caller
  EXPECT_EQ(run_expecting_unchanged_on_failure(integrator("pendulum_gl4_n50"), 0.0, s), kStatusBadInput);
  s = scenario("smooth");
  s.p[0] = INFINITY;
  EXPECT_EQ(run_expecting_unchanged_on_failure(integrator("smooth_radau5_n3"), 0.0, s), kStatusBadInput);
}

TEST(Status, HugeFiniteInputIsNotABadInputButFailsCleanly) {
  Scenario s = scenario("crane");
  s.x0[3] = 1e300;  // the cable's speed and angular rate: their product in der(omega) overflows
  s.x0[5] = 1e300;
  const int status = run_expecting_unchanged_on_failure(integrator("crane_gl4_n4"), 0.0, s);
  EXPECT_TRUE(status == kStatusNonfinite || status == kStatusSingular || status == kStatusNewton) << status;
}

TEST(Status, DivergingNewtonIterationsAreReported) {
  // The stiff Van der Pol over 5 s in 50 gl4 steps, the kite DAE over 1 s in
  // two: the matrix reused from the previous step (IFT-R) is too far from the
  // new stages and the corrections grow. Unchecked, Van der Pol ends in a
  // singular matrix a few steps later and the kite returns a tether-end
  // velocity of 2955 m/s (-42.9 at small steps) with status 0. At 1000 and
  // 100 steps the same check passes.
  EXPECT_EQ(run_expecting_unchanged_on_failure(integrator("vanderpol_gl4_n50_h5"), 0.0, scenario("vanderpol")),
            kStatusNewton);
  EXPECT_EQ(run_expecting_unchanged_on_failure(integrator("kite_dae_gl4_n2"), 0.0, scenario("kite_dae")), kStatusNewton);
  EXPECT_EQ(run_expecting_unchanged_on_failure(integrator("vanderpol_gl4_n1000_h5"), 0.0, scenario("vanderpol")), 0);
  EXPECT_EQ(run_expecting_unchanged_on_failure(integrator("kite_dae_gl4_n100"), 0.0, scenario("kite_dae")), 0);
}

TEST(Status, SingularAlgebraicJacobianIsReported) {
  // 0 = w^2 + 1: dg/dw = 2w vanishes at the guess w = 0, so the first
  // consistency iteration meets a zero pivot.
  Scenario s = scenario("no_consistent_z");
  s.z0[0] = 0.0;
  EXPECT_EQ(run_expecting_unchanged_on_failure(integrator("no_consistent_z_gl2_n1"), 0.0, s), kStatusSingular);
}

TEST(Status, SingularNewtonMatrixIsReported) {
  // gl2, h = 0.1: M = 1 - h/2 k vanishes at k = 20; at k = -3 one step is
  // the stability function R(-0.3).
  const GeneratedIntegrator& g = integrator("linear_gl2_n1");
  Scenario s = scenario("linear");
  std::vector<double> x(1, 7.0), dx(2, 7.0);
  ASSERT_EQ(g.integrate(0.0, s.x0.data(), nullptr, s.p.data(), x.data(), dx.data()), 0);
  EXPECT_NEAR(x[0], (1 - 0.15) / (1 + 0.15), 1e-15);  // R(z) = (1 + z/2)/(1 - z/2), z = -0.3
  s.p[0] = 20.0;
  x.assign(1, 7.0);
  dx.assign(2, 7.0);
  EXPECT_EQ(g.integrate(0.0, s.x0.data(), nullptr, s.p.data(), x.data(), dx.data()), 1) << "STATUS_SINGULAR";
  EXPECT_EQ(x[0], 7.0);
  EXPECT_EQ(dx[0], 7.0);
}

TEST(Status, SingularCoupledBlockIsReportedByLuAndQr) {
  // x and y form one 2x2 block: LU searches a pivot among both rows, QR
  // reflects both; at k = 20, c = 0 the block I - h/2 J is zero.
  for (const char* name : {"coupled_linear_gl2_n1", "coupled_linear_gl2_n1_qr"}) {
    Scenario s = scenario("coupled_linear");
    EXPECT_EQ(run_expecting_unchanged_on_failure(integrator(name), 0.0, s), 0) << name;
    s.p = {20.0, 0.0};
    EXPECT_EQ(run_expecting_unchanged_on_failure(integrator(name), 0.0, s), kStatusSingular) << name;
  }
}

TEST(Status, ZeroCableLengthGivesNonFiniteStatus) {
  // 1/xL with xL = 0: the model itself divides by zero; the integrator must
  // report it rather than return infinities.
  const GeneratedIntegrator& g = integrator("crane_erk4_n5");
  Scenario s = scenario("crane");
  s.x0[2] = 0.0;
  s.x0[3] = 0.0;
  std::vector<double> x(static_cast<std::size_t>(g.nx)), dx(static_cast<std::size_t>(g.nx * g.nw()));
  EXPECT_NE(g.integrate(0.0, s.x0.data(), s.u.data(), s.p.data(), x.data(), dx.data()), 0);
}

}  // namespace
}  // namespace irkgen_test
