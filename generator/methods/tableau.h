// Butcher tableaux, computed rather than typed in.
//
// Collocation methods (Gauss-Legendre, Radau IIA) are defined by their nodes
// c_i alone: a_ij = int_0^{c_i} l_j, b_j = int_0^1 l_j with l_j the Lagrange
// basis on the nodes (thesis eq. 2.22), and the extrapolation matrix
// D_ij = l_j(1 + c_i) (eq. 2.51) initialises the next step's stages.
// Diagonally implicit methods (SDIRK, ESDIRK) are given in exact rational
// or closed form (gamma the root of its L-stability polynomial), with their
// embedded weights and a continuous extension of their own.
// Everything is computed in long double with Eigen.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace irkgen::methods {

using Real = long double;
using Matrix = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
using Vector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;

enum class Family { Explicit, GaussLegendre, RadauIIA, DiagonallyImplicit };

struct Tableau {
  std::string name;  // CLI name, e.g. "gl4"
  Family family = Family::Explicit;
  int order = 0;
  Matrix a;
  Vector b;
  Vector c;
  // D: the next step's stages from this step's, K_i <- sum_j D_ij K_j
  // (implicit methods only; collocation eq. 2.51, the continuous extension's
  // derivative at 1 + c_i for diagonally implicit ones).
  Matrix extrapolation;
  // b^ of an embedded method of order embedded_order (empty without one):
  // h sum_j (b_j - b^_j) k_j estimates a step's local error.
  Vector embedded;
  int embedded_order = 0;
  int dense_order = 0;   // order of the continuous output
  // The continuous extension x(t_n + tau h) = x_n + h sum_j b_j(tau) k_j of
  // a diagonally implicit method: b_j(tau) = sum_m dense(j, m) tau^(m+1).
  Matrix dense;

  int stages() const { return static_cast<int>(b.size()); }
  bool is_explicit() const { return family == Family::Explicit; }
  // c_s = 1 and a_sj = b_j (Radau IIA): the last stage is the step's end
  // point (thesis eq. 4.4).
  bool stiffly_accurate() const { return family == Family::RadauIIA || is_diagonally_implicit(); }
  bool is_collocation() const { return family == Family::GaussLegendre || family == Family::RadauIIA; }
  // a lower triangular: the stages' Newton blocks are one stage's each.
  bool is_diagonally_implicit() const { return family == Family::DiagonallyImplicit; }
  bool has_embedded_pair() const { return embedded.size() > 0; }
};

// Names accepted by --method, in the order --help lists them.
const std::vector<std::string>& method_names();
// The implicit ones, space-separated (what refusals of explicit methods name).
std::string implicit_method_names();

// Throws std::invalid_argument for an unknown name.
Tableau make_tableau(const std::string& name);

// Collocation tableau for arbitrary distinct nodes in [0, 1].
Tableau collocation(const std::string& name, Family family, int order, const Vector& nodes);

// Roots of the shifted Legendre polynomial P_s(2x - 1) (Gauss-Legendre nodes).
Vector gauss_legendre_nodes(int s);
// Radau IIA nodes: roots of P_s(2x-1) - P_{s-1}(2x-1); the last node is 1.
Vector radau_iia_nodes(int s);

// Evaluates the Lagrange basis polynomial l_j on `nodes` at tau.
Real lagrange(const Vector& nodes, int j, Real tau);

// Weights of the polynomial through (0, v_0), (c_1, v_1) .. (c_s, v_s) at
// tau: v(tau) = sum_i w_i v_i with w_0 = P_0(tau), w_i = P_i(tau) of thesis
// eq. 4.8 (nodes must be nonzero).
Vector interpolation_weights(const Vector& nodes, Real tau);

// The collocation polynomial of a step at t_n + tau h (thesis Alg. 5.1):
// der(x) = sum_m derivative_m k_m (eq. 2.17), x = x_n + h sum_m integral_m
// k_m (eq. 2.29), z = algebraic_0 z_n + sum_m algebraic_m Z_m (eq. 4.10).
struct DenseOutputWeights {
  Vector derivative;  // l_m(tau), m = 1..s
  Vector integral;    // int_0^tau l_m
  Vector algebraic;   // P_0(tau) .. P_s(tau) (eq. 4.8)
};
DenseOutputWeights dense_output_weights(const Vector& nodes, Real tau);
// The same weights for any implicit tableau: the collocation polynomial, or
// a diagonally implicit method's continuous extension, with z interpolated
// through (t_n, z_n) and the stages of distinct nonzero nodes (the others'
// weights are zero).
DenseOutputWeights dense_output_weights(const Tableau& tableau, Real tau);

}  // namespace irkgen::methods
