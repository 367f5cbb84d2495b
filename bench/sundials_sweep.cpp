// The SUNDIALS side of the benchmark report (bench/report.py): for the model
// of the generated integrator it is linked with (SWEEP_PREFIX), a tight
// reference and, per accuracy, the loosest tolerance at which CVODES (ODEs)
// or IDAS (DAEs) with forward sensitivities reaches it, and the time of a
// solve there. The model functions are irkgen's own public ones, so both
// sides integrate the same code.
//   sundials_sweep_<model> ACCURACY... < "t0 x0 [z0] u p"
// prints "reference x..." and per accuracy
// "row ACCURACY TOLERANCE STEPS ERROR US simultaneous|staggered FRESH_US":
// US with the solver set up once and reinitialised per solve, FRESH_US with
// a solver created, set up and freed in every solve.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <vector>

#include "tolerance_sweep.h"
#if SWEEP_DAE
#include "dae_reference.h"
#endif

#define IRKGEN_CAT2(a, b) a##b
#define IRKGEN_CAT(a, b) IRKGEN_CAT2(a, b)
#define P(name) IRKGEN_CAT(SWEEP_PREFIX, name)
#define M(name) IRKGEN_CAT(SWEEP_MACRO, name)
#include SWEEP_HEADER

namespace {

using Vector = std::vector<double>;

Vector read(std::size_t n) {
  Vector v(n);
  for (double& x : v)
    if (!(std::cin >> x)) {
      std::fprintf(stderr, "expected t0, x0[%d], %su[%d], p[%d] on stdin\n", M(NX), SWEEP_DAE ? "z0, " : "", M(NU),
                   M(NP));
      std::exit(2);
    }
  return v;
}

void print(const char* label, const Vector& v) {
  std::printf("%s", label);
  for (double x : v) std::printf(" %.17g", x);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  const double t0 = read(1)[0];
  const Vector x0 = read(M(NX));
#if SWEEP_DAE
  const Vector z0 = read(M(NZ));
#endif
  const Vector u = read(M(NU)), p = read(M(NP));
  irkgen_test::ReferenceOptions tight;
  tight.rtol = tight.atol = 1e-13;
  tight.sensitivities = false;
#if SWEEP_DAE
  const irkgen_test::DaeProblem problem{M(NX), M(NZ), M(NU), M(NP), P(residual), P(residual_jacobian)};
  const auto ref = irkgen_test::idas_solve(problem, t0, M(HORIZON), x0, z0, u, p, tight);
  print("reference", ref.x);
  auto make_solve = [&](const irkgen_test::ReferenceOptions& o) {
    auto solver = std::make_shared<irkgen_test::IdasSolver>(problem, o);
    return [solver, &x0, &z0, &u, &p, t0] { return solver->solve(t0, M(HORIZON), x0, z0, u, p); };
  };
  auto fresh_solve = [&](const irkgen_test::ReferenceOptions& o) {
    return irkgen_test::idas_solve(problem, t0, M(HORIZON), x0, z0, u, p, o);
  };
#else
  irkgen_test::OdeProblem problem;
  problem.nx = M(NX);
  problem.nu = M(NU);
  problem.np = M(NP);
  problem.rhs = P(rhs);
  problem.jacobian = P(rhs_jacobian);
  const auto ref = irkgen_test::cvodes_solve(problem, t0, M(HORIZON), x0, u, p, tight);
  print("reference", ref.x);
  auto make_solve = [&](const irkgen_test::ReferenceOptions& o) {
    auto solver = std::make_shared<irkgen_test::CvodesSolver>(problem, o);
    return [solver, &x0, &u, &p, t0] { return solver->solve(t0, M(HORIZON), x0, u, p); };
  };
  auto fresh_solve = [&](const irkgen_test::ReferenceOptions& o) {
    return irkgen_test::cvodes_solve(problem, t0, M(HORIZON), x0, u, p, o);
  };
#endif
  for (int i = 1; i < argc; ++i) {
    const double accuracy = std::atof(argv[i]);
    const irkgen_bench::SweepPoint s = irkgen_bench::loosest_tolerance(accuracy, ref.x, make_solve);
    irkgen_test::ReferenceOptions o;
    o.rtol = o.atol = s.tolerance;
    o.sensitivity_error_control = false;
    o.staggered = s.staggered;
    const double fresh_us = irkgen_bench::best_of_three_us([&] { fresh_solve(o); });
    std::printf("row %g %.3g %ld %.3e %.6g %s %.6g\n", accuracy, s.tolerance, s.steps, s.error, s.us,
                s.staggered ? "staggered" : "simultaneous", fresh_us);
    std::fflush(stdout);
  }
  return 0;
}
