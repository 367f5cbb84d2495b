// libFuzzer harness of one generated integrator, built twice (double and
// single precision) with ASan + UBSan. The fuzz bytes choose every input
// (t0, x0, z0, u, p, and with --sens adjoint or --hessian the seed mem->lambda): NaN,
// +-Inf, denormals, huge values or the model's scenario perturbed by up to
// 10% of (1 + |value|). Checked for every input:
//  - a non-finite input returns STATUS_BAD_INPUT and a finite one never does;
//  - the status is one the header defines; on a nonzero status x_end,
//    dx_end, z_end, dz_end (and mem->adj, mem->hess) are unchanged;
//  - on STATUS_OK every output (and continuous-output value) is finite;
//  - for well-scaled inputs where both builds succeed without a Newton
//    recovery, the single build agrees with the double one within the bound
//    of its rounding of the inputs propagated by the sensitivities, plus its
//    rounding in every step:
//    |xs_i - xd_i| <= kRoundingGrowth * eps_single * (1 + |xd_i| + sum_j |dxd_i/dw_j| |w_j|).
//    (A recovery in one build runs more iterations than the other: the two
//    results then differ by Newton errors within their NEWTON_TOL, not by
//    rounding.)
//
// Built per integrator (tests/fuzz/CMakeLists.txt) with IRKGEN_DOUBLE /
// IRKGEN_SINGLE (function prefixes), IRKGEN_DOUBLE_MACRO / IRKGEN_SINGLE_MACRO
// (macro prefixes), their headers, IRKGEN_SCENARIO (the model's name in
// tests/support/model_scenarios.h) and, for an output group, IRKGEN_GROUP
// (its name) and IRKGEN_GROUP_MACRO (its part of the macro names, e.g. forces_);
// IRKGEN_NEWTON_CHECK when the integrator has STATUS_NEWTON (implicit methods),
// IRKGEN_ADJOINT when it is generated with --sens adjoint, and IRKGEN_HESSIAN
// too with --hessian.
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include IRKGEN_DOUBLE_HEADER
#include IRKGEN_SINGLE_HEADER
#include "support/model_scenarios.h"

#define IRKGEN_CAT_(a, b) a##b
#define IRKGEN_CAT(a, b) IRKGEN_CAT_(a, b)
#define D(name) IRKGEN_CAT(IRKGEN_DOUBLE, name)
#define DM(name) IRKGEN_CAT(IRKGEN_DOUBLE_MACRO, name)
#define S(name) IRKGEN_CAT(IRKGEN_SINGLE, name)
#define SM(name) IRKGEN_CAT(IRKGEN_SINGLE_MACRO, name)

namespace {

constexpr int nx = DM(NX), nz = DM(NZ), nu = DM(NU), np = DM(NP), nw = DM(NW);
#ifdef IRKGEN_ADJOINT
constexpr int n_seeds = nx + nz;  // mem->lambda: of x(T), then z(T)
#else
constexpr int n_seeds = 0;
#endif
#ifdef IRKGEN_HESSIAN
constexpr int n_hess = DM(HESS_SIZE);
#else
constexpr int n_hess = 0;
#endif
constexpr int n_inputs = 1 + nx + nz + nu + np + n_seeds;  // t0, x0, z0, u, p, the seed
#ifdef IRKGEN_GROUP
constexpr int n_y = IRKGEN_CAT(DM(IRKGEN_GROUP_MACRO), POINTS) * IRKGEN_CAT(DM(IRKGEN_GROUP_MACRO), NY);
#else
constexpr int n_y = 0;
#endif
// How far the single build's rounding in the steps may add to one rounding
// of every input propagated to x_end: 4 roundings' worth per step. Measured
// worst cases over fuzzing: 0.7 (crane gl4, 4 steps), 1.3 (crane erk4, 5 steps).
constexpr double kRoundingGrowth = 4.0 * DM(STEPS);

// One buffer per output, filled with a sentinel so that "unchanged" can be checked.
constexpr double kSentinel = 12345.0;
template <class Real>
struct Outputs {
  std::vector<Real> x = std::vector<Real>(nx, kSentinel), dx = std::vector<Real>(nx * nw, kSentinel);
  std::vector<Real> z = std::vector<Real>(nz + 1, kSentinel), dz = std::vector<Real>(nz * nw + 1, kSentinel);
  std::vector<Real> y = std::vector<Real>(n_y + 1), dy = std::vector<Real>(n_y * nw + 1);
  std::vector<Real> adj = std::vector<Real>(n_seeds > 0 ? nw : 0, kSentinel);  // mem->adj after the call
  std::vector<Real> hess = std::vector<Real>(n_hess, kSentinel);                // mem->hess after the call

  bool unchanged() const {
    for (const std::vector<Real>* v : {&x, &dx, &z, &dz, &adj, &hess})
      for (Real e : *v)
        if (e != static_cast<Real>(kSentinel)) return false;
    return true;
  }
  bool finite() const {
    for (const std::vector<Real>* v : {&x, &z, &y, &adj, &hess})
      for (Real e : *v)
        if (!std::isfinite(e)) return false;
    if (DM(SENSITIVITIES))
      for (const std::vector<Real>* v : {&dx, &dz, &dy})
        for (Real e : *v)
          if (!std::isfinite(e)) return false;
    return true;
  }
};

// The steps that needed a Newton recovery, of the last call.
template <class Memory>
long recovered(const Memory& mem) {
#ifdef IRKGEN_NEWTON_CHECK
  return mem.newton_recovered;
#else
  (void)mem;
  return 0;
#endif
}

template <class Real, class Memory, class Integrate>
int run(Integrate integrate, const std::vector<double>& w, Outputs<Real>& out, long& recoveries) {
  std::vector<Real> in(n_inputs + 1);
  for (int i = 0; i < n_inputs; ++i) {
    // Out-of-range conversions to float are undefined: saturate to +-Inf as IEEE rounding would.
    const double v = w[static_cast<std::size_t>(i)];
    in[static_cast<std::size_t>(i)] = std::fabs(v) > FLT_MAX && std::isfinite(v) && sizeof(Real) < sizeof(double)
                                          ? static_cast<Real>(std::copysign(INFINITY, v))
                                          : static_cast<Real>(v);
  }
  static Memory mem;
#ifdef IRKGEN_ADJOINT
  for (int i = 0; i < n_seeds; ++i) mem.lambda[i] = in[static_cast<std::size_t>(n_inputs - n_seeds + i)];
  for (int i = 0; i < nw; ++i) mem.adj[i] = static_cast<Real>(kSentinel);
#endif
#ifdef IRKGEN_HESSIAN
  for (int i = 0; i < n_hess; ++i) mem.hess[i] = static_cast<Real>(kSentinel);
#endif
  const Real* x0 = in.data() + 1;
  const Real* u = x0 + nx + nz;
  const Real* p = u + nu;
  (void)p;
#if DM(NZ) > 0
  const Real* z0 = x0 + nx;
  const int status = integrate(&mem, in[0], x0, z0, u, p, out.x.data(), out.dx.data(), out.z.data(), out.dz.data()
#else
  const int status = integrate(&mem, in[0], x0, u, p, out.x.data(), out.dx.data()
#endif
#ifdef IRKGEN_GROUP
                               , out.y.data(), out.dy.data()
#endif
  );
  recoveries = recovered(mem);
#ifdef IRKGEN_ADJOINT
  out.adj.assign(mem.adj, mem.adj + nw);
#endif
#ifdef IRKGEN_HESSIAN
  out.hess.assign(mem.hess, mem.hess + n_hess);
#endif
  return status;
}

// Each input from three bytes: a selector and a 16-bit fraction r in [-1, 1].
std::vector<double> decode(const std::uint8_t* data, std::size_t size, bool& well_scaled) {
  const irkgen_test::Scenario sc = irkgen_test::scenario(IRKGEN_SCENARIO);
  std::vector<double> w = {0.0};
  const std::vector<double> seed(static_cast<std::size_t>(n_seeds), 1.0);
  for (const std::vector<double>* part : {&sc.x0, &sc.z0, &sc.u, &sc.p, &seed})
    w.insert(w.end(), part->begin(), part->end());
  well_scaled = true;
  for (int i = 0; i < n_inputs && 3 * static_cast<std::size_t>(i) + 2 < size; ++i) {
    const std::uint8_t* b = data + 3 * i;
    const double r = (b[1] | b[2] << 8) / 32767.5 - 1.0;
    double& v = w[static_cast<std::size_t>(i)];
    switch (b[0] % 32) {
      case 0: v = NAN; break;
      case 1: v = INFINITY; break;
      case 2: v = -INFINITY; break;
      case 3: v = r * 1000 * DBL_TRUE_MIN; break;  // double denormals
      case 4: v = r * 1e-40; break;                // float denormals
      case 5: v = std::copysign(1e300, r) * (1.5 + r); break;
      case 6: v = r * 1e20; break;
      case 7: v = (b[1] & 1) ? -0.0 : 0.0; break;
      default: v += 0.1 * (1 + std::fabs(v)) * r; continue;  // well-scaled
    }
    well_scaled = false;
  }
  return w;
}

bool known_status(int status) {
  return status == DM(STATUS_OK) || status == DM(STATUS_SINGULAR) || status == DM(STATUS_NONFINITE) ||
         status == DM(STATUS_BAD_INPUT)
#if DM(NZ) > 0
         || status == DM(STATUS_INCONSISTENT)
#endif
#ifdef IRKGEN_NEWTON_CHECK
         || status == DM(STATUS_NEWTON)
#endif
      ;
}

void require(bool condition) {
  if (!condition) std::abort();
}

template <class Real>
void check_one(int status, const Outputs<Real>& out, bool finite_inputs) {
  require(known_status(status));
  require((status == DM(STATUS_BAD_INPUT)) == !finite_inputs);
  if (status != DM(STATUS_OK)) require(out.unchanged());
  else require(out.finite());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  bool well_scaled = false;
  const std::vector<double> w = decode(data, size, well_scaled);
  bool finite = true, finite_single = true;
  for (double v : w) {
    finite = finite && std::isfinite(v);
    finite_single = finite_single && std::isfinite(v) && std::fabs(v) <= FLT_MAX;
  }
  Outputs<D(real)> od;
  Outputs<S(real)> os;
  long recovered_double = 0, recovered_single = 0;
  const int sd = run<D(real), D(memory)>(D(integrate), w, od, recovered_double);
  const int ss = run<S(real), S(memory)>(S(integrate), w, os, recovered_single);
  check_one(sd, od, finite);
  check_one(ss, os, finite_single);
  if (!well_scaled || sd != DM(STATUS_OK) || ss != SM(STATUS_OK) || !DM(SENSITIVITIES)) return 0;
  if (recovered_double > 0 || recovered_single > 0) return 0;
  for (int i = 0; i < nx; ++i) {
    double propagated = 0;
    for (int j = 0; j < nw; ++j) {
      const int input = 1 + j + (j < nx ? 0 : nz);  // w = (x0, u, p): z0 is a guess, not a direction
      propagated += std::fabs(od.dx[static_cast<std::size_t>(i * nw + j)]) * std::fabs(w[static_cast<std::size_t>(input)]);
    }
    const double bound = kRoundingGrowth * FLT_EPSILON * (1 + std::fabs(od.x[static_cast<std::size_t>(i)]) + propagated);
    require(std::fabs(os.x[static_cast<std::size_t>(i)] - od.x[static_cast<std::size_t>(i)]) <= bound);
  }
  return 0;
}
