// Initial values, controls and parameters of the test models (as in the
// model files' comments and the thesis, chapter 6), shared by the accuracy
// tests and the benchmarks.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace irkgen_test {

struct Scenario {
  std::vector<double> x0, u, p;
  std::vector<double> z0 = {};  // DAEs: the guess of the algebraic states
};

// The chain of `masses` masses (models/chain.irk --const N=masses): the free
// ones on the line from the origin to the end at (1, 0, 0), at rest; u moves
// the end. The benchmarks' chains of 4 and 6 masses.
inline Scenario chain_at_rest(int masses) {
  const int free = masses - 2;
  Scenario s;
  s.x0.assign(static_cast<std::size_t>(6 * free + 3), 0.0);
  for (int i = 0; i < free; ++i) s.x0[static_cast<std::size_t>(i)] = (i + 1.0) / (masses - 1);
  s.x0[static_cast<std::size_t>(6 * free)] = 1;
  s.u = {0.1, -0.1, 0.2};
  return s;
}

inline Scenario scenario(const std::string& model) {
  if (model == "crane") return {{0.5, 0.1, 0.7, -0.1, 0.5, -0.07, 0.2, -0.3}, {0.0, 0.0}, {}};
  if (model == "vanderpol") return {{2.0, 0.0}, {}, {}};
  if (model == "smooth") return {{0.8, -0.3, 0.1}, {0.5}, {2.0}};
  if (model == "linear") return {{1.0}, {}, {-3.0}};
  if (model == "coupled_linear") return {{1.0, 0.5}, {}, {-3.0, 0.5}};
  if (model == "powerkite")
    return {{1.8261491104133108e+03, -6.1793768093777084e-04, 1.2482299672679698e+00, 1.8798977497982448e+00,
             -1.4310790791611280e-02, -3.2443876182601417e-02, 0.0, -1.1192641909248593e-02, 1.4999999999999980e+00,
             0.0},
            {1.5862461986409171e+00, 1.4902492591136915e-02, 2.2292400910763355e-15},
            {}};
  if (model == "pendulum") return {{1.0, -5.0, 1.0, 0.1, -0.5, 0.1}, {0.0}, {}, {-1.5, -0.3, -0.3, -3.0, 19.0}};
  if (model == "mass_matrix") return {{0.5, -0.2, 0.3}, {}, {1.5}, {0.1}};
  if (model == "fully_implicit") return {{0.4, -0.3}, {0.2}, {}};
  if (model == "kite_dae")
    return {{43.30127018922193, 0.0, 25.0, 0.0, 10.0, 0.0, 50.0, 0.0, 0.0, 0.8, 0.0}, {0.0, 0.0, 0.8}, {}, {0.4}};
  if (model == "rober") return {{1.0, 0.0, 0.0}, {}, {}};
  if (model == "hires") return {{1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0057}, {}, {}};
  if (model == "constant_linear") return {{1.0}, {}, {}};
  if (model == "no_consistent_z") return {{1.0}, {}, {}, {0.7}};
  if (model == "quadrotor")
    return {{0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.1, -0.05, 0.02}, {1.3, 1.2, 1.25, 1.22}, {}};
  if (model == "odd_chain") return {{0.1, 0.05, -0.05, 0.02, -0.1, 0.0, 0.3, 0.0, -0.2, 0.1, 0.05}, {0.5}, {}};
  // N = 4: chain_at_rest(4), spelled out for tests/contract/budget.py, which reads these lines.
  if (model == "chain" || model == "chain4_scalar")
    return {{1.0 / 3, 2.0 / 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0}, {0.1, -0.1, 0.2}, {}};
  throw std::invalid_argument("no scenario for model " + model);
}

}  // namespace irkgen_test
