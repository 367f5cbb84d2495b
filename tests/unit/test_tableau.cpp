// Butcher tableaux: the simplifying order conditions, stability functions and
// extrapolation matrices of the computed methods; the diagonally implicit
// methods against ARKODE's tables of the same methods.
#include <gtest/gtest.h>

#include <arkode/arkode_butcher_dirk.h>

#include <cmath>
#include <complex>
#include <utility>

#include "methods/tableau.h"

namespace {

using namespace irkgen::methods;

constexpr long double kTol = 1e-15L;

// B(p): sum_i b_i c_i^(k-1) = 1/k, k = 1..p
bool condition_b(const Tableau& t, int p) {
  for (int k = 1; k <= p; ++k) {
    long double sum = 0;
    for (int i = 0; i < t.stages(); ++i) sum += t.b(i) * std::pow(t.c(i), k - 1);
    if (std::fabs(sum - 1.0L / k) > kTol) return false;
  }
  return true;
}

// C(q): sum_j a_ij c_j^(k-1) = c_i^k / k
bool condition_c(const Tableau& t, int q) {
  for (int k = 1; k <= q; ++k)
    for (int i = 0; i < t.stages(); ++i) {
      long double sum = 0;
      for (int j = 0; j < t.stages(); ++j) sum += t.a(i, j) * std::pow(t.c(j), k - 1);
      if (std::fabs(sum - std::pow(t.c(i), k) / k) > kTol) return false;
    }
  return true;
}

// D(r): sum_i b_i c_i^(k-1) a_ij = b_j (1 - c_j^k) / k
bool condition_d(const Tableau& t, int r) {
  for (int k = 1; k <= r; ++k)
    for (int j = 0; j < t.stages(); ++j) {
      long double sum = 0;
      for (int i = 0; i < t.stages(); ++i) sum += t.b(i) * std::pow(t.c(i), k - 1) * t.a(i, j);
      if (std::fabs(sum - t.b(j) * (1 - std::pow(t.c(j), k)) / k) > kTol) return false;
    }
  return true;
}

using Complex = std::complex<long double>;

// R(z) = 1 + z b^T (I - z A)^-1 1
Complex stability(const Tableau& t, Complex z) {
  const int s = t.stages();
  Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic> m(s, s);
  for (int i = 0; i < s; ++i)
    for (int j = 0; j < s; ++j) m(i, j) = (i == j ? Complex(1) : Complex(0)) - z * t.a(i, j);
  const Eigen::Matrix<Complex, Eigen::Dynamic, 1> ones = Eigen::Matrix<Complex, Eigen::Dynamic, 1>::Ones(s);
  const Eigen::Matrix<Complex, Eigen::Dynamic, 1> k = m.partialPivLu().solve(ones);
  Complex sum = 1;
  for (int i = 0; i < s; ++i) sum += z * t.b(i) * k(i);
  return sum;
}

// The (s, s) Pade approximant of exp: P(z) / P(-z), P(z) = sum_k (2s-k)! s! / ((2s)! k! (s-k)!) z^k.
Complex pade(int s, Complex z) {
  auto fact = [](int n) { long double f = 1; for (int i = 2; i <= n; ++i) f *= i; return f; };
  Complex num = 0, den = 0;
  for (int k = 0; k <= s; ++k) {
    const long double c = fact(2 * s - k) * fact(s) / (fact(2 * s) * fact(k) * fact(s - k));
    num += c * std::pow(z, k);
    den += c * std::pow(-z, k);
  }
  return num / den;
}

class Gauss : public ::testing::TestWithParam<int> {};

TEST_P(Gauss, OrderConditions) {
  const int s = GetParam();
  const Tableau t = make_tableau("gl" + std::to_string(2 * s));
  EXPECT_EQ(t.order, 2 * s);
  EXPECT_TRUE(condition_b(t, 2 * s));
  EXPECT_FALSE(condition_b(t, 2 * s + 1));
  EXPECT_TRUE(condition_c(t, s));
  EXPECT_TRUE(condition_d(t, s));
}

TEST_P(Gauss, StabilityFunctionIsPade) {
  const int s = GetParam();
  const Tableau t = make_tableau("gl" + std::to_string(2 * s));
  for (Complex z : {Complex(-0.5), Complex(-3, 2), Complex(0.1, -1), Complex(-40, 0)})
    EXPECT_LT(std::abs(stability(t, z) - pade(s, z)), 1e-14L * std::abs(pade(s, z))) << "z = " << z;
}

TEST(Gauss, StabilityFunctionsOfThesis) {
  // Thesis eq. 2.43-2.45 written out.
  const Complex z(-1.7L, 0.6L);
  EXPECT_LT(std::abs(stability(make_tableau("gl2"), z) - (-(z + 2.0L) / (z - 2.0L))), 1e-15L);
  EXPECT_LT(std::abs(stability(make_tableau("gl4"), z) - (z * z + 6.0L * z + 12.0L) / (z * z - 6.0L * z + 12.0L)), 1e-15L);
  EXPECT_LT(std::abs(stability(make_tableau("gl6"), z) -
                     -(z * z * z + 12.0L * z * z + 60.0L * z + 120.0L) / (z * z * z - 12.0L * z * z + 60.0L * z - 120.0L)),
            1e-15L);
}

TEST(Gauss, NodesOfThesis) {
  const Tableau t = make_tableau("gl4");  // eq. 2.24
  EXPECT_NEAR(static_cast<double>(t.c(0)), 0.5 - std::sqrt(3.0) / 6, 1e-16);
  EXPECT_NEAR(static_cast<double>(t.c(1)), 0.5 + std::sqrt(3.0) / 6, 1e-16);
  EXPECT_NEAR(static_cast<double>(t.a(0, 1)), 0.25 - std::sqrt(3.0) / 6, 1e-16);  // eq. 2.27
}

INSTANTIATE_TEST_SUITE_P(Stages, Gauss, ::testing::Values(1, 2, 3, 4));

class Radau : public ::testing::TestWithParam<int> {};

TEST_P(Radau, OrderConditionsAndStiffAccuracy) {
  const int s = GetParam();
  const Tableau t = make_tableau("radau" + std::to_string(2 * s - 1));
  EXPECT_TRUE(condition_b(t, 2 * s - 1));
  EXPECT_FALSE(condition_b(t, 2 * s));
  EXPECT_TRUE(condition_c(t, s));
  EXPECT_TRUE(condition_d(t, s - 1));
  EXPECT_EQ(t.c(s - 1), 1.0L);
  for (int j = 0; j < s; ++j) EXPECT_NEAR(static_cast<double>(t.a(s - 1, j)), static_cast<double>(t.b(j)), 1e-16);
}

TEST_P(Radau, LStable) {
  const Tableau t = make_tableau("radau" + std::to_string(2 * GetParam() - 1));
  EXPECT_LT(std::abs(stability(t, Complex(-1e8L))), 1e-7L);
  for (Complex z : {Complex(-0.1, 5), Complex(-10, -3), Complex(-1000)}) EXPECT_LT(std::abs(stability(t, z)), 1.0L);
}

INSTANTIATE_TEST_SUITE_P(Stages, Radau, ::testing::Values(1, 2, 3));

TEST(Collocation, ExtrapolationIsExactForLowDegreePolynomials) {
  // sum_j D_ij q(c_j) = q(1 + c_i) for degree(q) < s (thesis eq. 2.50-2.51).
  for (const char* name : {"gl4", "gl6", "gl8", "radau3", "radau5"}) {
    const Tableau t = make_tableau(name);
    for (int degree = 0; degree < t.stages(); ++degree)
      for (int i = 0; i < t.stages(); ++i) {
        long double sum = 0;
        for (int j = 0; j < t.stages(); ++j) sum += t.extrapolation(i, j) * std::pow(t.c(j), degree);
        EXPECT_NEAR(static_cast<double>(sum), static_cast<double>(std::pow(1 + t.c(i), degree)), 1e-13) << name;
      }
  }
  // Thesis eq. 2.53 for gl4: D_11 = l_1(1 + c_1) = 1 - sqrt(3).
  const Tableau gl4 = make_tableau("gl4");
  EXPECT_NEAR(static_cast<double>(gl4.extrapolation(0, 0)), 1 - std::sqrt(3.0), 1e-15);
}

// The order conditions of every rooted tree up to order 4, residuals of
// sum b Phi(t) = 1 / t! for the trees of order p.
std::vector<long double> tree_conditions(const Tableau& t, int p) {
  const Vector& b = t.b;
  const Vector& c = t.c;
  const Vector ac = t.a * c, c2 = c.cwiseProduct(c);
  switch (p) {
    case 1: return {b.sum() - 1};
    case 2: return {b.dot(c) - 0.5L};
    case 3: return {b.dot(c2) - 1.0L / 3, b.dot(ac) - 1.0L / 6};
    default:
      return {b.dot(c2.cwiseProduct(c)) - 0.25L, b.dot(c.cwiseProduct(ac)) - 0.125L,
              b.dot(t.a * c2) - 1.0L / 12, b.dot(t.a * ac) - 1.0L / 24};
  }
}

bool order_conditions(const Tableau& t, int order, long double tol) {
  for (int p = 1; p <= order; ++p)
    for (long double r : tree_conditions(t, p))
      if (std::fabs(r) > tol) return false;
  return true;
}

struct DirkCase {
  const char* name;
  int order;
  int stage_order;
  bool explicit_first_stage;
};

class Dirk : public ::testing::TestWithParam<DirkCase> {};

TEST_P(Dirk, OrderConditionsStageOrderStiffAccuracy) {
  const DirkCase m = GetParam();
  const Tableau t = make_tableau(m.name);
  EXPECT_EQ(t.family, Family::DiagonallyImplicit);
  EXPECT_EQ(t.order, m.order);
  EXPECT_TRUE(order_conditions(t, m.order, 1e-17L));
  EXPECT_FALSE(condition_b(t, m.order + 1));
  EXPECT_TRUE(condition_c(t, m.stage_order));
  EXPECT_FALSE(condition_c(t, m.stage_order + 1));
  const long double gamma = t.a(t.stages() - 1, t.stages() - 1);
  for (int i = 0; i < t.stages(); ++i) {
    EXPECT_EQ(t.a(i, i), i == 0 && m.explicit_first_stage ? 0 : gamma) << "one diagonal value, i = " << i;
    for (int j = i + 1; j < t.stages(); ++j) EXPECT_EQ(t.a(i, j), 0.0L) << "lower triangular";
    EXPECT_EQ(t.a(t.stages() - 1, i), t.b(i)) << "stiffly accurate";
  }
  EXPECT_NEAR(static_cast<double>(t.c(t.stages() - 1)), 1.0, 1e-18);
}

TEST_P(Dirk, LStable) {
  const Tableau t = make_tableau(GetParam().name);
  EXPECT_LT(std::abs(stability(t, Complex(-1e8L))), 1e-7L);
  for (long double y : {0.01L, 0.5L, 1.0L, 3.0L, 10.0L, 100.0L, 1e4L})
    EXPECT_LE(std::abs(stability(t, Complex(0, y))), 1.0L + 1e-15L) << "A-stable on the imaginary axis, y = " << y;
  for (Complex z : {Complex(-0.1, 5), Complex(-10, -3), Complex(-1000)}) EXPECT_LT(std::abs(stability(t, z)), 1.0L);
}

TEST_P(Dirk, ContinuousExtension) {
  const DirkCase m = GetParam();
  const Tableau t = make_tableau(m.name);
  EXPECT_EQ(t.dense_order, std::min(m.order, 3));
  for (long double tau : {0.0L, 0.3L, 0.75L, 1.0L}) {
    const DenseOutputWeights w = dense_output_weights(t, tau);
    // The order conditions of the extension at tau: sum b_j(tau) Phi_j = tau^rho / gamma(t).
    const Vector c2 = t.c.cwiseProduct(t.c);
    EXPECT_NEAR(static_cast<double>(w.integral.sum()), static_cast<double>(tau), 1e-17);
    EXPECT_NEAR(static_cast<double>(w.integral.dot(t.c)), static_cast<double>(tau * tau / 2), 1e-17);
    if (t.dense_order >= 3) {
      EXPECT_NEAR(static_cast<double>(w.integral.dot(c2)), static_cast<double>(tau * tau * tau / 3), 1e-17);
      EXPECT_NEAR(static_cast<double>(w.integral.dot(t.a * t.c)), static_cast<double>(tau * tau * tau / 6), 1e-17);
    }
    EXPECT_NEAR(static_cast<double>(w.derivative.sum()), 1.0, 1e-17);
    EXPECT_NEAR(static_cast<double>(w.algebraic.sum()), 1.0, 1e-15) << "z: weights of an interpolant";
  }
  const DenseOutputWeights end = dense_output_weights(t, 1);
  for (int j = 0; j < t.stages(); ++j) EXPECT_NEAR(static_cast<double>(end.integral(j)), static_cast<double>(t.b(j)), 1e-17);
  // The next step's stages from the extension's derivative at 1 + c_i: weights summing to one.
  for (int i = 0; i < t.stages(); ++i) EXPECT_NEAR(static_cast<double>(t.extrapolation.row(i).sum()), 1.0, 1e-15);
}

INSTANTIATE_TEST_SUITE_P(Methods, Dirk,
                         ::testing::Values(DirkCase{"sdirk2", 2, 1, false},
                                           DirkCase{"esdirk3", 3, 2, true},
                                           DirkCase{"esdirk4", 4, 2, true}),
                         [](const ::testing::TestParamInfo<DirkCase>& info) { return std::string(info.param.name); });

// ARKODE's tables of the same methods (its SDIRK_2_1_2 is another method).
TEST(Dirk, SameCoefficientsAsArkode) {
  for (const auto& [name, id] : {std::pair{"esdirk3", ARKODE_ESDIRK324L2SA_4_2_3}, std::pair{"esdirk4", ARKODE_ARK436L2SA_DIRK_6_3_4}}) {
    const Tableau t = make_tableau(name);
    const ARKodeButcherTable table = ARKodeButcherTable_LoadDIRK(id);
    ASSERT_NE(table, nullptr);
    ASSERT_EQ(table->stages, t.stages());
    EXPECT_EQ(table->q, t.order);
    for (int i = 0; i < t.stages(); ++i) {
      EXPECT_NEAR(table->c[i], static_cast<double>(t.c(i)), 4e-16) << name << " c_" << i;
      EXPECT_NEAR(table->b[i], static_cast<double>(t.b(i)), 4e-16) << name << " b_" << i;
      for (int j = 0; j < t.stages(); ++j) EXPECT_NEAR(table->A[i][j], static_cast<double>(t.a(i, j)), 4e-16) << name;
    }
    if (t.embedded.size() > 0) {
      ASSERT_NE(table->d, nullptr);
      EXPECT_EQ(table->p, t.embedded_order);
      for (int i = 0; i < t.stages(); ++i) EXPECT_NEAR(table->d[i], static_cast<double>(t.embedded(i)), 4e-16) << name;
    }
    ARKodeButcherTable_Free(table);
  }
}

// The embedded method of esdirk4: order 3 exactly (its local error estimate
// is of order 4).
TEST(Dirk, EmbeddedMethodOfOrderThree) {
  Tableau t = make_tableau("esdirk4");
  ASSERT_EQ(t.embedded.size(), t.stages());
  t.b = t.embedded;
  EXPECT_TRUE(order_conditions(t, 3, 1e-17L));
  EXPECT_FALSE(order_conditions(t, 4, 1e-6L));
  for (const char* other : {"sdirk2", "esdirk3"}) EXPECT_EQ(make_tableau(other).embedded.size(), 0) << other;
}

TEST(Explicit, OrderConditionsUpToFour) {
  for (int p = 1; p <= 4; ++p) {
    const Tableau t = make_tableau("erk" + std::to_string(p));
    const auto& a = t.a;
    const auto& b = t.b;
    const auto& c = t.c;
    EXPECT_TRUE(condition_b(t, p)) << t.name;
    EXPECT_FALSE(condition_b(t, p + 1)) << t.name;
    for (int i = 0; i < t.stages(); ++i)
      for (int j = i; j < t.stages(); ++j) EXPECT_EQ(a(i, j), 0.0L) << "not explicit";
    const Vector ac = a * c;
    if (p >= 3) {
      EXPECT_NEAR(static_cast<double>(b.dot(ac)), 1.0 / 6, 1e-16) << t.name;
    }
    if (p >= 4) {
      EXPECT_NEAR(static_cast<double>(b.dot(c.cwiseProduct(ac))), 1.0 / 8, 1e-16);
      EXPECT_NEAR(static_cast<double>(b.dot(a * c.cwiseProduct(c))), 1.0 / 12, 1e-16);
      EXPECT_NEAR(static_cast<double>(b.dot(a * ac)), 1.0 / 24, 1e-16);
    }
  }
}

}  // namespace
