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
  static const std::vector<std::string> names{"erk1", "erk2", "erk3",   "erk4",   "gl2",   "gl4",
                                              "gl6",  "gl8",  "radau1", "radau3", "radau5"};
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
  throw std::invalid_argument("unknown method '" + name + "'");
}

}  // namespace irkgen::methods
