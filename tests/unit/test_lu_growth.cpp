// The generated LU's pivoting against dense partial pivoting (issue 14): the
// unrolled factorisations of tests/support/emit_lu_cases.cpp (Newton-matrix
// patterns in the generator's fill-reducing order) on random values and on
// stiff M = I - h A (x) J, A the Gauss-Legendre tableau, J with entries over
// six decades. The run-time pivot search covers every row that can be
// nonzero, so the pivots are those of dense partial pivoting on the
// reordered matrix: the same growth, and P M = L U to rounding. Against
// dense partial pivoting in the model's own order, the growth differs only
// by the order; its ratio is printed for the record and bounded loosely.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "lu_cases.h"
#include "methods/tableau.h"

namespace {

using Dense = std::vector<std::vector<double>>;

double max_abs(const Dense& a) {
  double m = 0;
  for (const auto& row : a)
    for (double v : row) m = std::max(m, std::fabs(v));
  return m;
}

// max |U| / max |A| of dense Gaussian elimination with partial pivoting.
double dense_growth(Dense a) {
  const std::size_t m = a.size();
  const double scale = max_abs(a);
  double largest = 0;
  for (std::size_t k = 0; k < m; ++k) {
    std::size_t p = k;
    for (std::size_t i = k + 1; i < m; ++i)
      if (std::fabs(a[i][k]) > std::fabs(a[p][k])) p = i;
    std::swap(a[k], a[p]);
    for (std::size_t j = k; j < m; ++j) largest = std::max(largest, std::fabs(a[k][j]));
    for (std::size_t i = k + 1; i < m; ++i) {
      const double l = a[i][k] / a[k][k];
      for (std::size_t j = k + 1; j < m; ++j) a[i][j] -= l * a[k][j];
    }
  }
  return largest / scale;
}

struct Figures {
  double growth = 0, worst_ratio = 0;  // largest growth; largest growth over the model order's
};

// Factorises M (in the case's order) with the generated code; checks P M = L U
// and the growth against dense partial pivoting, and records it in figures.
void check_instance(int k, const Dense& model_order, Figures& figures, const std::string& what) {
  const int m = static_cast<int>(model_order.size());
  const int* order = lucase_order[k];
  Dense reordered(model_order.size(), std::vector<double>(model_order.size()));
  std::vector<double> a(static_cast<std::size_t>(m * m)), dinv(static_cast<std::size_t>(m));
  std::vector<int> perm(static_cast<std::size_t>(m));
  for (int r = 0; r < m; ++r) {
    perm[static_cast<std::size_t>(r)] = r;
    for (int c = 0; c < m; ++c)
      a[static_cast<std::size_t>(r * m + c)] = reordered[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] =
          model_order[static_cast<std::size_t>(order[r])][static_cast<std::size_t>(order[c])];
  }
  EXPECT_EQ(lucase_factorize(k, a.data(), perm.data(), dinv.data()), 0) << what;
  const double scale = max_abs(reordered);
  double u_max = 0;
  for (int r = 0; r < m; ++r)
    for (int c = r; c < m; ++c) u_max = std::max(u_max, std::fabs(a[static_cast<std::size_t>(r * m + c)]));
  const double growth = u_max / scale;
  EXPECT_NEAR(growth, dense_growth(reordered), 1e-9 * growth) << what << ": pivots other than partial pivoting's";
  for (int r = 0; r < m; ++r) {
    EXPECT_NEAR(dinv[static_cast<std::size_t>(r)] * a[static_cast<std::size_t>(r * m + r)], 1.0, 1e-14) << what;
    for (int c = 0; c < m; ++c) {
      double lu = 0;  // (L U)(r, c), L unit lower triangular
      for (int j = 0; j <= std::min(r, c); ++j)
        lu += (j == r ? 1.0 : a[static_cast<std::size_t>(r * m + j)]) * a[static_cast<std::size_t>(j * m + c)];
      const double expected = reordered[static_cast<std::size_t>(perm[static_cast<std::size_t>(r)])][static_cast<std::size_t>(c)];
      EXPECT_NEAR(lu, expected, 1e-14 * m * growth * scale) << what << ": (LU)(" << r << "," << c << ")";
    }
  }
  figures.growth = std::max(figures.growth, growth);
  figures.worst_ratio = std::max(figures.worst_ratio, growth / dense_growth(model_order));
}

TEST(LuGrowth, PivotsAreDensePartialPivotingsOnRandomAndStiffMatrices) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> uniform(-1, 1), decades(0, 6);
  Figures random, stiff;
  for (int k = 0; k < LUCASE_COUNT; ++k) {
    const int s = lucase_stages[k], n = lucase_states[k], m = s * n, differential = n - lucase_algebraic[k];
    const irkgen::methods::Tableau gauss = irkgen::methods::make_tableau("gl" + std::to_string(2 * s));
    // Unknown r is stage r / n, state r % n: every stage block has J's pattern;
    // an algebraic state's column only in its own stage's rows.
    auto local = [&](int r, int c) { return c % n < differential || r / n == c / n; };
    auto in_pattern = [&](int r, int c) {
      return r == c || (local(r, c) && lucase_jacobian[k][(r % n) * n + c % n] != 0);
    };
    for (int sample = 0; sample < 40; ++sample) {
      // Random values on the pattern.
      Dense values(static_cast<std::size_t>(m), std::vector<double>(static_cast<std::size_t>(m), 0.0));
      for (int r = 0; r < m; ++r)
        for (int c = 0; c < m; ++c)
          if (in_pattern(r, c)) values[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = uniform(rng);
      check_instance(k, values, random, std::string(lucase_name[k]) + " random " + std::to_string(sample));
      // M = I - h A (x) J with |J| from 1 to 1e6, h = 0.1; for an algebraic
      // state no identity in its row and -J (f_z, g_z) in its own stage's
      // column (thesis eq. 4.5).
      Dense jacobian(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(n), 0.0));
      for (int r = 0; r < n; ++r)
        for (int c = 0; c < n; ++c)
          if (lucase_jacobian[k][r * n + c])
            jacobian[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = uniform(rng) * std::pow(10.0, decades(rng));
      Dense newton(static_cast<std::size_t>(m), std::vector<double>(static_cast<std::size_t>(m), 0.0));
      for (int r = 0; r < m; ++r)
        for (int c = 0; c < m; ++c) {
          const double j = jacobian[static_cast<std::size_t>(r % n)][static_cast<std::size_t>(c % n)];
          newton[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] =
              c % n >= differential ? (local(r, c) ? -j : 0.0)
                                    : (r == c ? 1.0 : 0.0) - 0.1 * static_cast<double>(gauss.a(r / n, c / n)) * j;
        }
      check_instance(k, newton, stiff, std::string(lucase_name[k]) + " stiff " + std::to_string(sample));
    }
  }
  std::printf("growth max |U| / max |M|: random %.3g, stiff %.3g; largest ratio to dense partial pivoting in the "
              "model's order: random %.3g, stiff %.3g\n",
              random.growth, stiff.growth, random.worst_ratio, stiff.worst_ratio);
  // Partial pivoting's growth is at most 2^(m-1) in theory, small in practice;
  // a different order changes it by small factors, not by orders of magnitude.
  EXPECT_LT(random.worst_ratio, 100.0);
  EXPECT_LT(stiff.worst_ratio, 100.0);
}

}  // namespace
