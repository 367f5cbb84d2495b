// The SUNDIALS side of a benchmark row: the loosest tolerance that reaches an
// accuracy, and the time of a solve there.
#pragma once

#include <cmath>
#include <vector>

#include "reference.h"
#include "timing.h"

namespace irkgen_bench {

struct SweepPoint {
  double tolerance = 0, error = 0, us = 0;
  long steps = 0;
  bool staggered = false;  // the faster corrector: staggered, else simultaneous
};

// The fastest of three median_us measurements: the machine's noise only adds.
template <class F>
double best_of_three_us(F&& f) {
  double best = median_us(f, 7, 50000);
  for (int i = 0; i < 2; ++i) best = std::fmin(best, median_us(f, 7, 50000));
  return best;
}

// Loosest rtol = atol = 10^(-k/4) whose state error against ref reaches the
// accuracy, sensitivities without error control (the accuracy is defined on
// the states), timed with the simultaneous and the staggered sensitivity
// corrector: the faster counts. make_solve(options) returns a callable that
// solves once with a solver set up for those options and returns a result
// with .x and .steps.
template <class MakeSolve>
SweepPoint loosest_tolerance(double accuracy, const std::vector<double>& ref, MakeSolve make_solve) {
  for (int k = 4; k <= 52; ++k) {
    irkgen_test::ReferenceOptions o;
    o.rtol = o.atol = std::pow(10.0, -k / 4.0);
    o.sensitivity_error_control = false;
    auto solve = make_solve(o);
    const auto r = solve();
    const double error = irkgen_test::max_relative_error(r.x, ref);
    if (error > accuracy) continue;
    SweepPoint p;
    p.tolerance = o.rtol;
    p.error = error;
    p.steps = r.steps;
    p.us = best_of_three_us([&] { solve(); });
    o.staggered = true;
    auto staggered = make_solve(o);
    const auto rs = staggered();
    const double us = best_of_three_us([&] { staggered(); });
    if (us < p.us && irkgen_test::max_relative_error(rs.x, ref) <= accuracy) {
      p.us = us;
      p.steps = rs.steps;
      p.error = irkgen_test::max_relative_error(rs.x, ref);
      p.staggered = true;
    }
    return p;
  }
  return {};
}

}  // namespace irkgen_bench
