// The discrete adjoint (--sens adjoint) against IFT-R forward sensitivities:
// the gradient lambda^T dx(T)/dw of one call against the call that computes
// all of dx(T)/dw, gl4 over 0.1 s in 10 steps on the crane and the chains of
// 4 and 6 masses (issue 34's bar: the chain of 6 at most 0.5x), and on the
// crane with its load group at 10 and 100 points, seeded too (thesis 3.4
// advises against adjoints with intermediate outputs). The two calls are
// timed in interleaved rounds; the ratio is each round's, median and range.
// Also: the memory struct's size, and the largest difference of adj from
// lambda^T (dx, dy) over the directions.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "adjoint_chain6_gl4_adjoint_integrator.h"
#include "adjoint_chain6_gl4_iftr_integrator.h"
#include "adjoint_chain_gl4_adjoint_integrator.h"
#include "adjoint_chain_gl4_iftr_integrator.h"
#include "adjoint_crane_gl4_adjoint_integrator.h"
#include "adjoint_crane_gl4_iftr_integrator.h"
#include "adjoint_crane10_gl4_adjoint_integrator.h"
#include "adjoint_crane10_gl4_iftr_integrator.h"
#include "adjoint_crane100_gl4_adjoint_integrator.h"
#include "adjoint_crane100_gl4_iftr_integrator.h"
#include "model_scenarios.h"
#include "timing.h"

namespace {

using Vector = std::vector<double>;
constexpr int kRounds = 7;

// forward(x0, u, x, dx, dy or null) and adjoint(x0, u, lambda, x, adj); `outputs` is
// ", y, dy" for a case with an output group (seeded after x(T)), else empty,
// and NY its values over all points.
#define IRKGEN_ADJOINT_CASE(name, label, NX, NU, NY, outputs)                                                     \
  Case {                                                                                                           \
    label, NX, NU, NY, sizeof(adjoint_##name##_gl4_iftr_memory), sizeof(adjoint_##name##_gl4_adjoint_memory),     \
        [](const double* x0, const double* u, double* x, double* dx, double* dy_out) {                             \
          static adjoint_##name##_gl4_iftr_memory mem;                                                             \
          static double y[NY + 1], dy[(NY + 1) * (NX + NU)];                                                       \
          (void)y;                                                                                                 \
          const int status = adjoint_##name##_gl4_iftr_integrate(&mem, 0.0, x0, u, nullptr, x, dx outputs);        \
          if (dy_out) std::copy(dy, dy + NY * (NX + NU), dy_out);                                                  \
          return status;                                                                                           \
        },                                                                                                         \
        [](const double* x0, const double* u, const double* lambda, double* x, double* adj) {                     \
          static adjoint_##name##_gl4_adjoint_memory mem;                                                          \
          static double y[NY + 1], dy[1];                                                                          \
          (void)y;                                                                                                 \
          (void)dy;                                                                                                \
          std::copy(lambda, lambda + NX + NY, mem.lambda);                                                         \
          const int status = adjoint_##name##_gl4_adjoint_integrate(&mem, 0.0, x0, u, nullptr, x, nullptr outputs); \
          std::copy(mem.adj, mem.adj + NX + NU, adj);                                                              \
          return status;                                                                                           \
        }                                                                                                          \
  }

struct Case {
  const char* label;
  int nx, nu, ny;
  std::size_t forward_memory, adjoint_memory;
  std::function<int(const double*, const double*, double*, double*, double*)> forward;  // dy may be null
  std::function<int(const double*, const double*, const double*, double*, double*)> adjoint;
};

}  // namespace

int main() {
#define IRKGEN_NO_OUTPUTS
#define IRKGEN_LOAD , y, dy
  const std::vector<Case> cases{IRKGEN_ADJOINT_CASE(crane, "crane", 8, 2, 0, IRKGEN_NO_OUTPUTS),
                                IRKGEN_ADJOINT_CASE(chain, "chain N=4", 15, 3, 0, IRKGEN_NO_OUTPUTS),
                                IRKGEN_ADJOINT_CASE(chain6, "chain N=6", 27, 3, 0, IRKGEN_NO_OUTPUTS),
                                IRKGEN_ADJOINT_CASE(crane10, "crane y:10", 8, 2, 20, IRKGEN_LOAD),
                                IRKGEN_ADJOINT_CASE(crane100, "crane y:100", 8, 2, 200, IRKGEN_LOAD)};
  std::printf("gl4 over 0.1 s in 10 steps, -O2: the adjoint gradient call (--sens adjoint) against the IFT-R call\n"
              "(all of dx/dw, and dy/dw of the load group at 10 or 100 points, y:N, whose values the adjoint seeds\n"
              "too); %d interleaved rounds, each the median of 15 batches; ratio per round, median (range)\n\n",
              kRounds);
  std::printf("%-12s %4s %12s %12s %22s %14s %14s %12s\n", "model", "NW", "ift-r us", "adjoint us", "adjoint / ift-r",
              "ift-r mem B", "adjoint mem B", "max rel diff");
  for (const Case& c : cases) {
    const irkgen_test::Scenario s =
        c.nx == 8 ? irkgen_test::scenario("crane") : irkgen_test::chain_at_rest(c.nx == 15 ? 4 : 6);
    const int nw = c.nx + c.nu, seeds = c.nx + c.ny;
    Vector x(static_cast<std::size_t>(c.nx)), dx(static_cast<std::size_t>(c.nx * nw)), adj(static_cast<std::size_t>(nw));
    Vector dy(static_cast<std::size_t>(c.ny * nw + 1));
    Vector lambda(static_cast<std::size_t>(seeds));
    for (int i = 0; i < seeds; ++i) lambda[static_cast<std::size_t>(i)] = std::sin(1.0 + i);
    if (c.forward(s.x0.data(), s.u.data(), x.data(), dx.data(), dy.data()) != 0 ||
        c.adjoint(s.x0.data(), s.u.data(), lambda.data(), x.data(), adj.data()) != 0) {
      std::printf("%s: a nonzero status\n", c.label);
      return 1;
    }
    double diff = 0;
    for (int w = 0; w < nw; ++w) {
      double expected = 0, scale = 0;
      for (int i = 0; i < seeds; ++i) {
        const double d = i < c.nx ? dx[static_cast<std::size_t>(i * nw + w)]
                                  : dy[static_cast<std::size_t>((i - c.nx) * nw + w)];
        expected += lambda[static_cast<std::size_t>(i)] * d;
        scale += std::fabs(lambda[static_cast<std::size_t>(i)] * d);
      }
      diff = std::max(diff, std::fabs(adj[static_cast<std::size_t>(w)] - expected) / std::max(scale, 1e-300));
    }
    std::vector<double> t_forward, t_adjoint, ratio;
    for (int round = 0; round < kRounds; ++round) {
      t_forward.push_back(
          irkgen_bench::median_us([&] { c.forward(s.x0.data(), s.u.data(), x.data(), dx.data(), nullptr); }));
      t_adjoint.push_back(irkgen_bench::median_us(
          [&] { c.adjoint(s.x0.data(), s.u.data(), lambda.data(), x.data(), adj.data()); }));
      ratio.push_back(t_adjoint.back() / t_forward.back());
    }
    std::printf("%-12s %4d %12.2f %12.2f %22s %14zu %14zu %12.1e\n", c.label, nw, irkgen_bench::median(t_forward),
                irkgen_bench::median(t_adjoint), irkgen_bench::spread(ratio).c_str(), c.forward_memory,
                c.adjoint_memory, diff);
  }
  return 0;
}
