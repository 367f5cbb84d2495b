// --hessian against the IFT-R forward call it extends (issue 34's bar: the
// crane, gl4, 10 steps over 0.1 s, at most 3x) and the --sens adjoint
// gradient call, on the crane and the chain of 4 masses: the Hessian call
// runs IFT-R's forward pass, keeps what the sweep reads, and sweeps back
// (adjoint/hessian.h). The calls are timed in interleaved rounds; each
// ratio is a round's, median and range. Also the memory structs' sizes, and
// the Hessian's largest difference from central differences of the IFT-R
// call's lambda^T dx/dw, relative to its largest entry.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "adjoint_chain_gl4_adjoint_integrator.h"
#include "adjoint_chain_gl4_iftr_integrator.h"
#include "adjoint_crane_gl4_adjoint_integrator.h"
#include "adjoint_crane_gl4_iftr_integrator.h"
#include "hessian_chain_gl4_integrator.h"
#include "hessian_crane_gl4_integrator.h"
#include "model_scenarios.h"
#include "timing.h"

namespace {

using Vector = std::vector<double>;
constexpr int kRounds = 7;

// forward(x0, u, x, dx), adjoint(x0, u, lambda, x, adj) and hessian(x0, u,
// lambda, x, dx, hess); NAME is name in capitals, for the header's macros.
#define IRKGEN_HESSIAN_CASE(name, NAME, label)                                                                        \
  Case {                                                                                                           \
    label, sizeof(adjoint_##name##_gl4_iftr_memory), sizeof(adjoint_##name##_gl4_adjoint_memory),                 \
        sizeof(hessian_##name##_gl4_memory),                                                                       \
        [](const double* x0, const double* u, double* x, double* dx) {                                            \
          static adjoint_##name##_gl4_iftr_memory mem;                                                             \
          return adjoint_##name##_gl4_iftr_integrate(&mem, 0.0, x0, u, nullptr, x, dx);                           \
        },                                                                                                         \
        [](const double* x0, const double* u, const double* lambda, double* x, double* adj) {                     \
          static adjoint_##name##_gl4_adjoint_memory mem;                                                          \
          std::copy(lambda, lambda + ADJOINT_##NAME##_GL4_ADJOINT_NX, mem.lambda);                                 \
          const int status = adjoint_##name##_gl4_adjoint_integrate(&mem, 0.0, x0, u, nullptr, x, nullptr);       \
          std::copy(mem.adj, mem.adj + ADJOINT_##NAME##_GL4_ADJOINT_NW, adj);                                      \
          return status;                                                                                           \
        },                                                                                                         \
        [](const double* x0, const double* u, const double* lambda, double* x, double* dx, double* hess) {        \
          static hessian_##name##_gl4_memory mem;                                                                  \
          std::copy(lambda, lambda + HESSIAN_##NAME##_GL4_NX, mem.lambda);                                         \
          const int status = hessian_##name##_gl4_integrate(&mem, 0.0, x0, u, nullptr, x, dx);                     \
          std::copy(mem.hess, mem.hess + HESSIAN_##NAME##_GL4_HESS_SIZE, hess);                                    \
          return status;                                                                                           \
        }                                                                                                          \
  }

struct Case {
  const char* label;
  std::size_t forward_memory, adjoint_memory, hessian_memory;
  std::function<int(const double*, const double*, double*, double*)> forward;
  std::function<int(const double*, const double*, const double*, double*, double*)> adjoint;
  std::function<int(const double*, const double*, const double*, double*, double*, double*)> hessian;
};

// lambda^T dx/dw of the forward call.
Vector gradient(const Case& c, const Vector& x0, const Vector& u, const Vector& lambda) {
  const std::size_t nx = x0.size(), nw = x0.size() + u.size();
  Vector x(nx), dx(nx * nw), g(nw, 0.0);
  if (c.forward(x0.data(), u.data(), x.data(), dx.data()) != 0) return {};
  for (std::size_t w = 0; w < nw; ++w)
    for (std::size_t i = 0; i < nx; ++i) g[w] += lambda[i] * dx[i * nw + w];
  return g;
}

// max |hess - central differences of the gradient| / max |hess|.
double difference_from_central(const Case& c, const irkgen_test::Scenario& s, const Vector& lambda,
                               const Vector& hess) {
  const std::size_t nx = s.x0.size(), nw = nx + s.u.size();
  double worst = 0, scale = 0;
  for (double h : hess) scale = std::max(scale, std::fabs(h));
  for (std::size_t j = 0; j < nw; ++j) {
    Vector x0p = s.x0, x0m = s.x0, up = s.u, um = s.u;
    double& wp = j < nx ? x0p[j] : up[j - nx];
    double& wm = j < nx ? x0m[j] : um[j - nx];
    const double eps = 1e-5 * (1 + std::fabs(wp));
    wp += eps;
    wm -= eps;
    const Vector gp = gradient(c, x0p, up, lambda), gm = gradient(c, x0m, um, lambda);
    if (gp.empty() || gm.empty()) return NAN;
    for (std::size_t i = j; i < nw; ++i)
      worst = std::max(worst, std::fabs(hess[i * (i + 1) / 2 + j] - (gp[i] - gm[i]) / (2 * eps)));
  }
  return worst / scale;
}

}  // namespace

int main() {
  const std::vector<Case> cases{IRKGEN_HESSIAN_CASE(crane, CRANE, "crane"),
                                IRKGEN_HESSIAN_CASE(chain, CHAIN, "chain N=4")};
  std::printf("gl4 over 0.1 s in 10 steps, -O2: the --hessian call (dx/dw, lambda^T dx/dw and lambda^T d2x/dw2)\n"
              "and the --sens adjoint gradient call against the IFT-R call (dx/dw); %d interleaved rounds, each the\n"
              "median of 15 batches; ratio per round, median (range)\n\n",
              kRounds);
  std::printf("%-10s %4s %10s %10s %10s %22s %22s %11s %11s %11s %10s\n", "model", "NW", "ift-r us", "adjoint us",
              "hessian us", "hessian / ift-r", "adjoint / ift-r", "ift-r B", "adjoint B", "hessian B", "vs central");
  for (const Case& c : cases) {
    const bool crane = std::string(c.label) == "crane";
    const irkgen_test::Scenario s = crane ? irkgen_test::scenario("crane") : irkgen_test::chain_at_rest(4);
    const int nx = static_cast<int>(s.x0.size()), nw = nx + static_cast<int>(s.u.size());
    Vector x(static_cast<std::size_t>(nx)), dx(static_cast<std::size_t>(nx * nw)), adj(static_cast<std::size_t>(nw));
    Vector hess(static_cast<std::size_t>(nw * (nw + 1) / 2)), lambda(static_cast<std::size_t>(nx));
    for (int i = 0; i < nx; ++i) lambda[static_cast<std::size_t>(i)] = std::sin(1.0 + i);
    if (c.hessian(s.x0.data(), s.u.data(), lambda.data(), x.data(), dx.data(), hess.data()) != 0) {
      std::printf("%s: a nonzero status\n", c.label);
      return 1;
    }
    const double difference = difference_from_central(c, s, lambda, hess);
    std::vector<double> t_forward, t_adjoint, t_hessian, hessian_ratio, adjoint_ratio;
    for (int round = 0; round < kRounds; ++round) {
      t_forward.push_back(irkgen_bench::median_us([&] { c.forward(s.x0.data(), s.u.data(), x.data(), dx.data()); }));
      t_adjoint.push_back(irkgen_bench::median_us(
          [&] { c.adjoint(s.x0.data(), s.u.data(), lambda.data(), x.data(), adj.data()); }));
      t_hessian.push_back(irkgen_bench::median_us(
          [&] { c.hessian(s.x0.data(), s.u.data(), lambda.data(), x.data(), dx.data(), hess.data()); }));
      hessian_ratio.push_back(t_hessian.back() / t_forward.back());
      adjoint_ratio.push_back(t_adjoint.back() / t_forward.back());
    }
    std::printf("%-10s %4d %10.2f %10.2f %10.2f %22s %22s %11zu %11zu %11zu %10.1e\n", c.label, nw,
                irkgen_bench::median(t_forward), irkgen_bench::median(t_adjoint), irkgen_bench::median(t_hessian),
                irkgen_bench::spread(hessian_ratio).c_str(), irkgen_bench::spread(adjoint_ratio).c_str(),
                c.forward_memory, c.adjoint_memory, c.hessian_memory, difference);
  }
  return 0;
}
