// Newton robustness and the error estimate (docs/ROBUSTNESS.md): the bounded
// recovery, the convergence test's diagnostics, sensitivities of recovered
// steps, and the Richardson estimate against the true error.
#include <cmath>

#include "scenarios.h"

namespace irkgen_test {
namespace {

constexpr int kStatusNewton = 5, kStatusInaccurate = 6;

// Robertson's kinetics at T = 40 (Hairer and Wanner II, IV.10; IVP test set).
const std::vector<double> kRoberAt40 = {0.7158270687193267, 9.185534764557270e-06, 0.2841637457458814};

double rober_error(const std::vector<double>& x) {
  double e = 0;  // relative, with y2's floor at its own size
  for (std::size_t i = 0; i < x.size(); ++i) e = std::fmax(e, std::fabs(x[i] - kRoberAt40[i]) / kRoberAt40[i]);
  return e;
}

TEST(NewtonRecovery, RobertsonsFirstStepConvergesAfterARecovery) {
  // Two modified iterations from K = 0 do not cross the initial layer; with
  // the recovery the call returns the published solution, without it 5.
  const GeneratedIntegrator& g = integrator("rober_radau5_n512");
  const RunResult r = run(g);
  EXPECT_LE(rober_error(r.x), 1e-6);
  const Diagnostics d = g.diagnostics();
  EXPECT_GE(d.recovered, 1);
  EXPECT_GT(d.iterations, 512 * 2 + 1);
  EXPECT_GT(d.theta2, 0.0);
  EXPECT_EQ(run(integrator("rober_radau5_n512_norecover"), scenario("rober"), 0.0, true).status, kStatusNewton);
}

// L-stable and stiffly accurate: esdirk4 reaches the published solutions of
// Robertson (T = 40) and HIRES (T = 321.8122, IVP test set) with fixed steps.
TEST(StiffAccuracy, Esdirk4ReachesThePublishedSolutions) {
  EXPECT_LE(rober_error(run(integrator("rober_esdirk4_n2048")).x), 1e-6);
  const std::vector<double> hires = {0.7371312573325668e-3, 0.1442485726316185e-3, 0.5888729740967575e-4,
                                     0.1175651343283149e-2, 0.2386356198831331e-2, 0.6238968252742796e-2,
                                     0.2849998395185769e-2, 0.2850001604814231e-2};
  const RunResult r = run(integrator("hires_esdirk4_n1024"));
  ASSERT_EQ(r.status, 0);
  for (std::size_t i = 0; i < hires.size(); ++i) EXPECT_NEAR(r.x[i], hires[i], 1e-4 * hires[i]) << "y" << i + 1;
}

// A DIRK's stages start from the line through the step's last two converged
// stages: at the default tolerance its iterations leave the pendulum (13
// steps, where esdirk4's error reaches 1e-6) within 1e-6 of the tightly
// iterated states, relative to 1 + |x| as the convergence test measures.
// (From the previous stage's unknowns they left 4e-6.)
TEST(StageGuesses, DirkIterationsLeaveLessThanTheMethodsError) {
  const RunResult r = run(integrator("pendulum_esdirk4_n13_h1")), tight = run(integrator("pendulum_esdirk4_n13_h1_tight"));
  std::vector<double> a = r.x, b = tight.x;
  a.insert(a.end(), r.z.begin(), r.z.end());
  b.insert(b.end(), tight.z.begin(), tight.z.end());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_LE(std::fabs(a[i] - b[i]), 1e-6 * (1 + std::fabs(b[i]))) << i;
}

TEST(NewtonRecovery, SinglePrecisionDoesNotFlagRoundingNoise) {
  const GeneratedIntegrator& g = integrator("rober_radau5_n512_single");
  const RunResult r = run(g);
  EXPECT_LE(rober_error(r.x), 1e-3);
}

TEST(NewtonRecovery, DiagnosticsCountEveryIteration) {
  // Small steps: every step converges in its two iterations.
  const GeneratedIntegrator& g = integrator("crane_gl4_n100");
  run(g);
  const Diagnostics d = g.diagnostics();
  EXPECT_EQ(d.recovered, 0);
  EXPECT_EQ(d.iterations, 1 + 100 * 2);  // --newton-init 1, --newton 2
  EXPECT_GE(d.theta2, 0.0);  // rates are recorded above NEWTON_FLOOR only
  EXPECT_LT(d.theta2, 0.01);
}

TEST(NewtonRecovery, SensitivitiesOfRecoveredStepsAreThoseOfTheConvergedStages) {
  // 4 gl4 steps over 1 s: the default iterations recover some steps. Their
  // IFT-R sensitivities agree with central differences of the same
  // discretisation iterated to convergence.
  const GeneratedIntegrator& g = integrator("crane_gl4_n4_h1");
  const GeneratedIntegrator& tight = integrator("crane_gl4_n4_h1_tight");
  const Scenario s = scenario("crane");
  const RunResult r = run(g, s);
  ASSERT_GE(g.diagnostics().recovered, 1);
  expect_close(r.dx, central_differences(tight, s).dx, g.nx, g.nw(), 1e-5, g.name);
}

TEST(NewtonRecovery, AStepAfterARecoveryIteratesWithAMatrixAtItsOwnGuess) {
  // 4 gl6 steps of the kite DAE over 1 s: the two iterations from the
  // extrapolated stages fall short in every step. IFT-R's step after a
  // recovered one factorises M at its initial guess, and its corrections
  // contract; with the last step's M they grew (theta^2 = 1 recorded).
  const GeneratedIntegrator& g = integrator("kite_dae_gl6_n4_h1");
  EXPECT_EQ(run(g).status, 0);
  const Diagnostics d = g.diagnostics();
  EXPECT_GE(d.recovered, 3);
  EXPECT_LT(d.theta2, 0.5);
}

TEST(WorstPath, EveryStepTakesEveryRecoveryAndConverges) {
  // --worst-path: NEWTON_RECOVER (8) recoveries in each of the 4 steps after
  // their 2 iterations, the first step's extra one: 1 + 4 (2 + 8) iterations,
  // each recovery at a refactorised M, so the stages converge and the results
  // are those of the tightly iterated integrator.
  const GeneratedIntegrator& g = integrator("crane_gl4_n4_h1_worst");
  const Scenario s = scenario("crane");
  const RunResult worst = run(g, s), tight = run(integrator("crane_gl4_n4_h1_tight"), s);
  ASSERT_EQ(worst.status, 0);
  const Diagnostics d = g.diagnostics();
  EXPECT_EQ(d.recovered, 4);
  EXPECT_EQ(d.iterations, 1 + 4 * (2 + 8));
  expect_close(worst.x, tight.x, g.nx, 1, 1e-10, g.name);
  expect_close(worst.dx, tight.dx, g.nx, g.nw(), 1e-9, g.name);
}

TEST(WorstPath, ADaesStepsAndConsistencyIterationsAllRun) {
  const GeneratedIntegrator& g = integrator("pendulum_radau5_n10_worst");
  const Scenario s = scenario("pendulum");
  const RunResult worst = run(g, s), converged = run(integrator("pendulum_radau5_n10_newton8"), s);
  ASSERT_EQ(worst.status, 0);
  const Diagnostics d = g.diagnostics();
  EXPECT_EQ(d.recovered, 10);
  EXPECT_EQ(d.iterations, 1 + 10 * (2 + 8));
  expect_close(worst.x, converged.x, g.nx, 1, 1e-9, g.name);
  expect_close(worst.z, converged.z, g.nz, 1, 1e-9, g.name);
}

// mem->error_estimate against the true error at T in the estimate's units,
// max_r |x_r - ref_r| / (atol + rtol |ref_r|) with the defaults 1e-6, 1e-3.
double scaled_error(const std::vector<double>& x, const std::vector<double>& ref) {
  double e = 0;
  for (std::size_t i = 0; i < x.size(); ++i) e = std::fmax(e, std::fabs(x[i] - ref[i]) / (1e-6 + 1e-3 * std::fabs(ref[i])));
  return e;
}

// The rhs first guess reaches the zero guess's solution: to rounding where
// both iterate to convergence, within the Newton tolerance at the default
// iterations, where the kite's one-step call from k_i = 0 needs a recovery
// and from f(x0, z0) converges in its iterations.
TEST(FirstGuess, RhsReachesTheSameSolution) {
  const RunResult zero = run(integrator("crane_gl4_n5_newton6")), rhs = run(integrator("crane_gl4_n5_rhs_newton6"));
  for (std::size_t i = 0; i < zero.x.size(); ++i) EXPECT_NEAR(rhs.x[i], zero.x[i], 1e-12 * std::fmax(1, std::fabs(zero.x[i])));
  const RunResult kite_zero = run(integrator("kite_dae_gl4_n1"));
  const GeneratedIntegrator& g = integrator("kite_dae_gl4_n1_rhs");
  const RunResult kite_rhs = run(g);
  EXPECT_EQ(g.diagnostics().recovered, 0);
  for (std::size_t i = 0; i < kite_zero.x.size(); ++i)
    EXPECT_NEAR(kite_rhs.x[i], kite_zero.x[i], 1e-6 * std::fmax(1, std::fabs(kite_zero.x[i])));
}

TEST(ErrorEstimate, RichardsonIsWithinAFactorOfTenOfTheTrueError) {
  for (const char* name : {"crane_gl4_n16_h1_estimate", "crane_gl4_n32_h1_estimate", "crane_erk4_n64_h1_estimate"}) {
    const GeneratedIntegrator& g = integrator(name);
    const ReferenceResult ref = reference(g);
    const RunResult r = run(g, scenario(g.model), 0.0, true);
    const double truth = scaled_error(r.x, ref.x), estimate = g.diagnostics().estimate;
    EXPECT_EQ(r.status, estimate > 1 ? kStatusInaccurate : 0) << name;
    EXPECT_GT(estimate, truth / 10) << name;
    EXPECT_LT(estimate, truth * 10) << name;
  }
}

// The sum of the embedded order-3 method's local estimates bounds the
// order-4 result's error from above (by a factor that grows like 1/h: on
// the crane 34x at 16 steps, 200x at 64), falls at about the embedded
// order, and changes no output.
TEST(ErrorEstimate, EmbeddedPairBoundsTheTrueErrorAndChangesNoOutput) {
  double estimates[3];
  int k = 0;
  for (const char* name : {"crane_esdirk4_n16_h1_estimate", "crane_esdirk4_n32_h1_estimate", "crane_esdirk4_n64_h1_estimate"}) {
    const GeneratedIntegrator& g = integrator(name);
    const ReferenceResult ref = reference(g);
    const RunResult r = run(g, scenario(g.model), 0.0, true);
    const double truth = scaled_error(r.x, ref.x), estimate = g.diagnostics().estimate;
    EXPECT_EQ(r.status, estimate > 1 ? kStatusInaccurate : 0) << name;
    EXPECT_GT(estimate, truth) << name;
    estimates[k++] = estimate;
  }
  EXPECT_GT(std::log2(estimates[1] / estimates[2]), 2.0) << estimates[1] << " " << estimates[2];
  const RunResult r = run(integrator("crane_esdirk4_n16_h1_estimate"), scenario("crane"), 0.0, true);
  const RunResult plain = run(integrator("crane_esdirk4_n16_h1"));
  EXPECT_EQ(r.x, plain.x);
  EXPECT_EQ(r.dx, plain.dx);
}

TEST(ErrorEstimate, DaeEstimateCoversZ) {
  // 4 steps, where the discretisation error dominates: the estimate does not
  // see the Newton error left by NEWTON_TOL, which both integrations share.
  const GeneratedIntegrator& g = integrator("pendulum_radau5_n4_estimate");
  const RunResult r = run(g, scenario(g.model), 0.0, true);
  const RunResult fine = run(integrator("pendulum_radau5_n64"));
  std::vector<double> y = r.x, y_fine = fine.x;
  y.insert(y.end(), r.z.begin(), r.z.end());
  y_fine.insert(y_fine.end(), fine.z.begin(), fine.z.end());
  const double truth = scaled_error(y, y_fine), estimate = g.diagnostics().estimate;
  EXPECT_GT(estimate, truth / 10);
  EXPECT_LT(estimate, truth * 10);
}

TEST(ErrorEstimate, InaccurateCallsStillWriteEveryOutput) {
  // 4 steps over 1 s: hundreds of units off (0.7 relative); the outputs are
  // those of the same integrator without the estimate.
  const GeneratedIntegrator& g = integrator("crane_gl4_n4_h1_estimate");
  const RunResult r = run(g, scenario("crane"), 0.0, true);
  EXPECT_EQ(r.status, kStatusInaccurate);
  EXPECT_GT(g.diagnostics().estimate, 1.0);
  const RunResult plain = run(integrator("crane_gl4_n4_h1"));
  EXPECT_EQ(r.x, plain.x);
  EXPECT_EQ(r.dx, plain.dx);
}

}  // namespace
}  // namespace irkgen_test
