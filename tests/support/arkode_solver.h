// ARKODE's ARKStep as the peer of irkgen's diagonally implicit methods: the
// implicit method of a given DIRK table at a fixed step, its Newton solver
// with the dense direct linear solver and the model's analytic Jacobian (from
// irkgen's own public rhs/rhs_jacobian, as reference.h), set up once and
// re-initialised for every solve, as a real-time user would run it.
#pragma once

#include <vector>

#include "reference.h"

namespace irkgen_test {

struct ArkodeOptions {
  int table = 0;         // ARKODE_DIRKTableID
  double rtol = 1e-10;   // the tolerances ARKODE's Newton convergence test scales with
  double atol = 1e-10;
  int max_newton = 10;   // Newton iterations per stage
};

class ArkodeSolver {
 public:
  ArkodeSolver(const OdeProblem& problem, const ArkodeOptions& options);
  ~ArkodeSolver();
  ArkodeSolver(const ArkodeSolver&) = delete;
  ArkodeSolver& operator=(const ArkodeSolver&) = delete;

  // x(t0 + horizon) after `steps` equal steps. Throws std::runtime_error
  // when ARKODE reports a failure.
  std::vector<double> solve(double t0, double horizon, int steps, const std::vector<double>& x0,
                            const std::vector<double>& u, const std::vector<double>& p);
  long steps_taken() const;  // by the last solve

 private:
  struct State;
  State* state_;
};

}  // namespace irkgen_test
