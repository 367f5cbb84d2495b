// Butcher tableaux: the simplifying order conditions, stability functions and
// extrapolation matrices of the computed methods.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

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
