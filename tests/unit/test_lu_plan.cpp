// The symbolic LU plan: whatever pivots partial pivoting picks at run time,
// every entry the numeric factorisation touches lies inside the plan's fill.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "codegen/linalg/lu.h"

namespace {

using irkgen::codegen::LuPlan;
using irkgen::codegen::Pattern;
using irkgen::codegen::plan_lu;

// Dense partial-pivoting LU that records which entries ever become nonzero.
Pattern touched_by_factorisation(std::vector<std::vector<double>> a) {
  const std::size_t m = a.size();
  Pattern touched(m, std::vector<bool>(m, false));
  auto mark = [&] {
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < m; ++j)
        if (a[i][j] != 0) touched[i][j] = true;
  };
  mark();
  for (std::size_t k = 0; k < m; ++k) {
    std::size_t p = k;
    for (std::size_t i = k + 1; i < m; ++i)
      if (std::fabs(a[i][k]) > std::fabs(a[p][k])) p = i;
    std::swap(a[k], a[p]);
    mark();
    if (a[k][k] == 0) continue;
    for (std::size_t i = k + 1; i < m; ++i) {
      const double l = a[i][k] / a[k][k];
      a[i][k] = l;
      for (std::size_t j = k + 1; j < m; ++j) a[i][j] -= l * a[k][j];
    }
    mark();
  }
  return touched;
}

TEST(LuPlan, FillCoversEveryPivotSequence) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> value(-10, 10);
  std::bernoulli_distribution present(0.25);
  for (int trial = 0; trial < 50; ++trial) {
    const std::size_t m = 4 + static_cast<std::size_t>(trial % 9);
    Pattern pattern(m, std::vector<bool>(m, false));
    for (std::size_t i = 0; i < m; ++i) {
      pattern[i][i] = true;
      for (std::size_t j = 0; j < m; ++j) pattern[i][j] = pattern[i][j] || present(rng);
    }
    const LuPlan plan = plan_lu(pattern);
    for (int sample = 0; sample < 20; ++sample) {
      std::vector<std::vector<double>> a(m, std::vector<double>(m, 0.0));
      for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = 0; j < m; ++j)
          if (pattern[i][j]) a[i][j] = value(rng) * (sample % 2 ? 1.0 : (i == j ? 1e-3 : 1.0));
      const Pattern touched = touched_by_factorisation(a);
      for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = 0; j < m; ++j)
          if (touched[i][j]) {
            ASSERT_TRUE(plan.fill[i][j]) << "entry (" << i << "," << j << ") outside the plan";
          }
    }
  }
}

TEST(LuPlan, DiagonalMatrixNeedsNoPivotSearch) {
  Pattern diag(5, std::vector<bool>(5, false));
  for (int i = 0; i < 5; ++i) diag[i][i] = true;
  const LuPlan plan = plan_lu(diag);
  EXPECT_EQ(plan.flops, 0);
  for (const auto& cand : plan.candidates) EXPECT_EQ(cand.size(), 1u);
}

TEST(LuPlan, StructurallySingularIsRefused) {
  Pattern p(3, std::vector<bool>(3, true));
  for (auto& row : p) row[1] = false;
  EXPECT_THROW(plan_lu(p), std::runtime_error);
}

// M = dF/dK of 2 stages of a DAE with 3 differential states and 1 algebraic
// one, all coupled (unknown i*4 + r): the algebraic state's column only in its
// own stage's rows, its row (the constraint) full.
Pattern two_stage_dae() {
  Pattern p(8, std::vector<bool>(8, true));
  for (int r = 0; r < 8; ++r)
    for (int c = 3; c < 8; c += 4) p[r][c] = r / 4 == c / 4;
  return p;
}

TEST(LuOrder, MarkowitzEliminatesEachStagesAlgebraicStateFirst) {
  // Thesis 4.1.3: dG/dZ is block diagonal over the stages, so each Z_i goes
  // first and the rest is a system in K only. Minimum degree on P + P^T sees
  // the constraint's full row and takes only one of them first.
  const Pattern p = two_stage_dae();
  const std::vector<int> order = irkgen::codegen::markowitz_order(p);
  EXPECT_EQ(order[0], 3);
  EXPECT_EQ(order[1], 7);
  const long markowitz = plan_lu(irkgen::codegen::reordered(p, order)).flops;
  const long degree = plan_lu(irkgen::codegen::reordered(p, irkgen::codegen::minimum_degree(p))).flops;
  EXPECT_LT(markowitz, degree);
  EXPECT_EQ(irkgen::codegen::fill_reducing_order(p), order);
}

}  // namespace
