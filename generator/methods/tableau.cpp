#include "methods/tableau.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace irkgen::methods {
namespace {

// Coefficients (lowest degree first) of the shifted Legendre polynomial
// P_s(2x - 1), by the three-term recurrence in the shifted variable.
std::vector<Real> shifted_legendre(int s) {
  std::vector<Real> p0{1}, p1{-1, 2};  // P_0 = 1, P_1 = 2x - 1
  if (s == 0) return p0;
  for (int n = 1; n < s; ++n) {
    // (n+1) P_{n+1} = (2n+1)(2x-1) P_n - n P_{n-1}
    std::vector<Real> next(static_cast<std::size_t>(n + 2), 0);
    for (std::size_t k = 0; k < p1.size(); ++k) {
      next[k] += (2 * n + 1) * -1 * p1[k];
      next[k + 1] += (2 * n + 1) * 2 * p1[k];
    }
    for (std::size_t k = 0; k < p0.size(); ++k) next[k] -= n * p0[k];
    for (Real& v : next) v /= (n + 1);
    p0 = p1;
    p1 = next;
  }
  return p1;
}

// Real roots of a polynomial with real, simple roots: eigenvalues of the
// companion matrix, then Newton polishing in long double.
Vector real_roots(const std::vector<Real>& coeffs) {
  const int n = static_cast<int>(coeffs.size()) - 1;
  Matrix companion = Matrix::Zero(n, n);
  for (int i = 1; i < n; ++i) companion(i, i - 1) = 1;
  for (int i = 0; i < n; ++i) companion(i, n - 1) = -coeffs[static_cast<std::size_t>(i)] / coeffs.back();
  Eigen::EigenSolver<Matrix> solver(companion);
  Vector roots(n);
  for (int i = 0; i < n; ++i) {
    Real x = solver.eigenvalues()(i).real();
    for (int it = 0; it < 50; ++it) {
      Real p = 0, dp = 0;
      for (int k = n; k >= 0; --k) {
        dp = dp * x + p;
        p = p * x + coeffs[static_cast<std::size_t>(k)];
      }
      if (dp == 0) break;
      const Real step = p / dp;
      x -= step;
      if (std::fabs(step) <= 4 * std::numeric_limits<Real>::epsilon() * std::fabs(x)) break;
    }
    roots(i) = x;
  }
  std::sort(roots.data(), roots.data() + n);
  return roots;
}

// Coefficients of l_j as a polynomial, for exact integration.
std::vector<Real> lagrange_coefficients(const Vector& nodes, int j) {
  std::vector<Real> poly{1};
  for (int m = 0; m < nodes.size(); ++m) {
    if (m == j) continue;
    const Real denom = nodes(j) - nodes(m);
    std::vector<Real> next(poly.size() + 1, 0);
    for (std::size_t k = 0; k < poly.size(); ++k) {
      next[k + 1] += poly[k] / denom;
      next[k] -= poly[k] * nodes(m) / denom;
    }
    poly = next;
  }
  return poly;
}

Real integrate_0_to(const std::vector<Real>& poly, Real x) {
  Real sum = 0, power = x;
  for (std::size_t k = 0; k < poly.size(); ++k, power *= x) sum += poly[k] * power / static_cast<Real>(k + 1);
  return sum;
}

Tableau explicit_tableau(const std::string& name, int order, const Matrix& a, const Vector& b) {
  Tableau t;
  t.name = name;
  t.family = Family::Explicit;
  t.order = order;
  t.a = a;
  t.b = b;
  t.c = a.rowwise().sum();  // internal consistency, eq. 2.5
  return t;
}

Tableau explicit_method(int order) {
  const Real half = 0.5L, third = 1.0L / 3, sixth = 1.0L / 6;
  Matrix a;
  Vector b;
  switch (order) {
    case 1:  // forward Euler, eq. 2.8
      a = Matrix::Zero(1, 1);
      b = Vector::Ones(1);
      break;
    case 2:  // explicit midpoint
      a = Matrix::Zero(2, 2);
      a(1, 0) = half;
      b = Vector::Zero(2);
      b(1) = 1;
      break;
    case 3:  // Heun's third-order method
      a = Matrix::Zero(3, 3);
      a(1, 0) = third;
      a(2, 1) = 2 * third;
      b = Vector::Zero(3);
      b(0) = 0.25L;
      b(2) = 0.75L;
      break;
    default:  // classic RK4, eq. 2.9
      a = Matrix::Zero(4, 4);
      a(1, 0) = half;
      a(2, 1) = half;
      a(3, 2) = 1;
      b = Vector::Zero(4);
      b << sixth, third, third, sixth;
  }
  return explicit_tableau("erk" + std::to_string(order), order, a, b);
}

// The continuous extension and the extrapolation D of a diagonally
// implicit tableau. With an explicit first stage (k_1 = f(t_n, x_n)) and
// k_s = f(t_{n+1}, x_{n+1}) (stiffly accurate), the cubic Hermite
// interpolant of x_n, x_{n+1} and both derivatives, of order 3 (the
// continuous output of order 3 of thesis 2.1.3); otherwise the weights
// of order s solving sum_j b_j(tau) c_j^m = tau^(m+1)/(m+1), m < s, which
// are all the order conditions for s <= 2.
void add_continuous_extension(Tableau& t) {
  const int s = t.stages();
  if (t.c(0) == 0) {
    // x(tau) = x_n + h [h01(tau) sum_j b_j k_j + h10(tau) k_1 + h11(tau) k_s] with
    // h01 = 3 tau^2 - 2 tau^3, h10 = tau - 2 tau^2 + tau^3, h11 = tau^3 - tau^2.
    t.dense = Matrix::Zero(s, 3);
    for (int j = 0; j < s; ++j) t.dense.row(j) << 0, 3 * t.b(j), -2 * t.b(j);
    t.dense.row(0) += (Matrix(1, 3) << 1, -2, 1).finished();
    t.dense.row(s - 1) += (Matrix(1, 3) << 0, -1, 1).finished();
    t.dense_order = 3;
  } else {
    if (s > 2) throw std::logic_error("no continuous extension for " + t.name);
    Matrix vandermonde(s, s);
    for (int m = 0; m < s; ++m)
      for (int j = 0; j < s; ++j) vandermonde(m, j) = std::pow(t.c(j), static_cast<Real>(m));
    const Matrix inverse = vandermonde.inverse();
    t.dense = Matrix(s, s);
    for (int j = 0; j < s; ++j)
      for (int m = 0; m < s; ++m) t.dense(j, m) = inverse(j, m) / (m + 1);
    t.dense_order = s;
  }
  t.extrapolation = Matrix(s, s);
  for (int i = 0; i < s; ++i) {
    const DenseOutputWeights w = dense_output_weights(t, 1 + t.c(i));
    t.extrapolation.row(i) = w.derivative.transpose();
  }
}

// Diagonally implicit methods: lower-triangular a with one diagonal value
// gamma (zero in an ESDIRK's explicit first stage), all stiffly accurate
// (b = the last row of a) and L-stable.
Tableau diagonally_implicit(const std::string& name, int order, const Matrix& a) {
  Tableau t;
  t.name = name;
  t.family = Family::DiagonallyImplicit;
  t.order = order;
  t.a = a;
  t.b = a.row(a.rows() - 1).transpose();
  t.c = a.rowwise().sum();
  add_continuous_extension(t);
  return t;
}

// Alexander's two-stage SDIRK of order 2 (Hairer & Wanner II, IV.6):
// gamma = 1 - sqrt(2)/2 makes it L-stable.
Tableau sdirk2() {
  const Real gamma = 1 - std::sqrt(2.0L) / 2;
  Matrix a(2, 2);
  a << gamma, 0, 1 - gamma, gamma;
  return diagonally_implicit("sdirk2", 2, a);
}

// ESDIRK3(2)4L[2]SA (Kennedy & Carpenter, NASA/TM-2016-219173): explicit
// first stage, stage order 2 (sum_j a_ij c_j = c_i^2 / 2), c_3 = 3/5, and
// gamma the root of 6 g^3 - 18 g^2 + 9 g - 1 near 0.4359 that makes it
// L-stable. The weights follow from the order conditions sum b_j c_j^m =
// 1/(m+1), m = 0..2, which stage order 2 makes sufficient for order 3.
Tableau esdirk3() {
  const Real gamma = real_roots({-1, 9, -18, 6})(1);
  const Real c2 = 2 * gamma, c3 = 0.6L;
  Matrix v(3, 3);
  v << 1, 1, 1, 0, c2, c3, 0, c2 * c2, c3 * c3;
  Vector rhs(3);
  rhs << 1 - gamma, 0.5L - gamma, 1.0L / 3 - gamma;
  const Vector b = v.fullPivLu().solve(rhs);
  const Real a32 = (c3 * c3 / 2 - gamma * c3) / c2;
  Matrix a = Matrix::Zero(4, 4);
  a(1, 0) = gamma;
  a(1, 1) = gamma;
  a(2, 0) = c3 - a32 - gamma;
  a(2, 1) = a32;
  a(2, 2) = gamma;
  a.block(3, 0, 1, 3) = b.transpose();
  a(3, 3) = gamma;
  return diagonally_implicit("esdirk3", 3, a);
}

// The implicit half of ARK4(3)6L[2]SA (Kennedy & Carpenter, Appl. Numer.
// Math. 44, 2003), gamma = 1/4: ARKODE's ARK436L2SA_DIRK_6_3_4 table, with
// its embedded method of order 3.
Tableau esdirk4() {
  auto q = [](Real n, Real d) { return n / d; };
  Matrix a = Matrix::Zero(6, 6);
  a(1, 0) = q(1, 4);
  a(2, 0) = q(8611, 62500);
  a(2, 1) = q(-1743, 31250);
  a(3, 0) = q(5012029, 34652500);
  a(3, 1) = q(-654441, 2922500);
  a(3, 2) = q(174375, 388108);
  a(4, 0) = q(15267082809, 155376265600);
  a(4, 1) = q(-71443401, 120774400);
  a(4, 2) = q(730878875, 902184768);
  a(4, 3) = q(2285395, 8070912);
  a(5, 0) = q(82889, 524892);
  a(5, 2) = q(15625, 83664);
  a(5, 3) = q(69875, 102672);
  a(5, 4) = q(-2260, 8211);
  for (int i = 1; i < 6; ++i) a(i, i) = q(1, 4);
  Tableau t = diagonally_implicit("esdirk4", 4, a);
  t.embedded = Vector(6);
  t.embedded << q(4586570599, 29645900160), 0, q(178811875, 945068544), q(814220225, 1159782912),
      q(-3700637, 11593932), q(61727, 225920);
  t.embedded_order = 3;
  return t;
}

}  // namespace

Real lagrange(const Vector& nodes, int j, Real tau) {
  Real v = 1;
  for (int m = 0; m < nodes.size(); ++m)
    if (m != j) v *= (tau - nodes(m)) / (nodes(j) - nodes(m));
  return v;
}

Vector interpolation_weights(const Vector& nodes, Real tau) {
  const int s = static_cast<int>(nodes.size());
  Vector w(s + 1);
  w(0) = 1;
  for (int j = 0; j < s; ++j) w(0) *= (tau - nodes(j)) / (0 - nodes(j));
  for (int i = 0; i < s; ++i) w(i + 1) = tau / nodes(i) * lagrange(nodes, i, tau);
  return w;
}

DenseOutputWeights dense_output_weights(const Vector& nodes, Real tau) {
  const int s = static_cast<int>(nodes.size());
  DenseOutputWeights w{Vector(s), Vector(s), interpolation_weights(nodes, tau)};
  for (int m = 0; m < s; ++m) {
    w.derivative(m) = lagrange(nodes, m, tau);
    w.integral(m) = integrate_0_to(lagrange_coefficients(nodes, m), tau);
  }
  return w;
}

DenseOutputWeights dense_output_weights(const Tableau& t, Real tau) {
  if (t.is_collocation()) return dense_output_weights(t.c, tau);
  const int s = t.stages();
  DenseOutputWeights w{Vector::Zero(s), Vector::Zero(s), Vector::Zero(s + 1)};
  for (int j = 0; j < s; ++j)
    for (int m = 0; m < t.dense.cols(); ++m) {
      w.integral(j) += t.dense(j, m) * std::pow(tau, static_cast<Real>(m + 1));
      w.derivative(j) += (m + 1) * t.dense(j, m) * std::pow(tau, static_cast<Real>(m));
    }
  std::vector<int> stages;  // of distinct nonzero nodes, the first of each
  for (int i = 0; i < s; ++i) {
    bool seen = t.c(i) == 0;
    for (int j : stages) seen = seen || t.c(j) == t.c(i);
    if (!seen) stages.push_back(i);
  }
  Vector nodes(static_cast<Eigen::Index>(stages.size()));
  for (std::size_t k = 0; k < stages.size(); ++k) nodes(static_cast<Eigen::Index>(k)) = t.c(stages[k]);
  const Vector p = interpolation_weights(nodes, tau);
  w.algebraic(0) = p(0);
  for (std::size_t k = 0; k < stages.size(); ++k) w.algebraic(stages[k] + 1) = p(static_cast<Eigen::Index>(k) + 1);
  return w;
}

Vector gauss_legendre_nodes(int s) { return real_roots(shifted_legendre(s)); }

Vector radau_iia_nodes(int s) {
  std::vector<Real> p = shifted_legendre(s);
  const std::vector<Real> q = shifted_legendre(s - 1);
  // For P_s(2x-1) - P_{s-1}(2x-1) the roots lie in (0, 1].
  for (std::size_t k = 0; k < q.size(); ++k) p[k] -= q[k];
  Vector roots = real_roots(p);
  roots(s - 1) = 1;  // exactly, so the method is stiffly accurate in print
  return roots;
}

Tableau collocation(const std::string& name, Family family, int order, const Vector& nodes) {
  const int s = static_cast<int>(nodes.size());
  Tableau t;
  t.name = name;
  t.family = family;
  t.order = order;
  t.c = nodes;
  t.a = Matrix(s, s);
  t.b = Vector(s);
  t.extrapolation = Matrix(s, s);
  for (int j = 0; j < s; ++j) {
    const std::vector<Real> lj = lagrange_coefficients(nodes, j);
    t.b(j) = integrate_0_to(lj, 1);
    for (int i = 0; i < s; ++i) {
      t.a(i, j) = integrate_0_to(lj, nodes(i));
      t.extrapolation(i, j) = lagrange(nodes, j, 1 + nodes(i));
    }
  }
  return t;
}

const std::vector<std::string>& method_names() {
  static const std::vector<std::string> names{"erk1",   "erk2",   "erk3",   "erk4",  "gl2",     "gl4",
                                              "gl6",    "gl8",    "radau1", "radau3", "radau5", "sdirk2",
                                              "esdirk3", "esdirk4"};
  return names;
}

std::string implicit_method_names() {
  std::string names;
  for (const std::string& name : method_names())
    if (!make_tableau(name).is_explicit()) names += (names.empty() ? "" : " ") + name;
  return names;
}

Tableau make_tableau(const std::string& name) {
  for (int order = 1; order <= 4; ++order)
    if (name == "erk" + std::to_string(order)) return explicit_method(order);
  for (int s = 1; s <= 4; ++s)
    if (name == "gl" + std::to_string(2 * s))
      return collocation(name, Family::GaussLegendre, 2 * s, gauss_legendre_nodes(s));
  for (int s = 1; s <= 3; ++s)
    if (name == "radau" + std::to_string(2 * s - 1))
      return collocation(name, Family::RadauIIA, 2 * s - 1, radau_iia_nodes(s));
  for (Tableau (*make)() : {sdirk2, esdirk3, esdirk4}) {
    Tableau t = make();
    if (t.name == name) return t;
  }
  throw std::invalid_argument("unknown method '" + name + "'");
}

}  // namespace irkgen::methods
