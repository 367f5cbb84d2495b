// Prints a tight CVODES reference x(T) (BDF, rtol = atol = 1e-13) for the
// model of the generated integrator it is linked with (REFERENCE_PREFIX):
//   reference_<model> t0 x0... u... p...    ->  x <NX numbers %.17g>
// Used by the precision study (qemu/study.py).
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "reference.h"

#define IRKGEN_CAT2(a, b) a##b
#define IRKGEN_CAT(a, b) IRKGEN_CAT2(a, b)
#define P(name) IRKGEN_CAT(REFERENCE_PREFIX, name)
#define M(name) IRKGEN_CAT(REFERENCE_MACRO, name)
#include REFERENCE_HEADER

int main(int argc, char** argv) {
  const int nx = M(NX), nu = M(NU), np = M(NP);
  if (argc != 2 + nx + nu + np) {
    std::fprintf(stderr, "usage: %s t0 x0[%d] u[%d] p[%d]\n", argv[0], nx, nu, np);
    return 2;
  }
  std::vector<double> in;
  for (int i = 1; i < argc; ++i) in.push_back(std::atof(argv[i]));
  irkgen_test::OdeProblem problem;
  problem.nx = nx;
  problem.nu = nu;
  problem.np = np;
  problem.rhs = [](double t, const double* x, const double* u, const double* p, double* f) { P(rhs)(t, x, u, p, f); };
  problem.jacobian = [](double t, const double* x, const double* u, const double* p, double* j) {
    P(rhs_jacobian)(t, x, u, p, j);
  };
  irkgen_test::ReferenceOptions o;
  o.rtol = o.atol = 1e-13;
  o.sensitivities = false;
  const std::vector<double> x0(in.begin() + 1, in.begin() + 1 + nx), u(in.begin() + 1 + nx, in.begin() + 1 + nx + nu),
      p(in.begin() + 1 + nx + nu, in.end());
  const irkgen_test::ReferenceResult r = irkgen_test::cvodes_solve(problem, in[0], M(HORIZON), x0, u, p, o);
  std::printf("x");
  for (double v : r.x) std::printf(" %.17g", v);
  std::printf("\n");
  return 0;
}
