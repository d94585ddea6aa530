// DCT Poisson solver (basso/core/poisson.h): exact inversion of div∇ up to a constant, on odd,
// even and degenerate sizes; the gradient/divergence pair; bad input.

#include "basso/core/poisson.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

namespace basso {
namespace {

// A random smooth field: a sum of a few low-frequency sines and cosines with random phases.
std::vector<float> smooth_field(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<float> u(static_cast<std::size_t>(rows) * cols);
  struct Wave {
    double amplitude, fx, fy, phase;
  };
  std::vector<Wave> waves;
  for (int k = 0; k < 6; ++k)
    waves.push_back(
        {uniform(rng) * 2.0 - 1.0, uniform(rng) * 3.0, uniform(rng) * 3.0, uniform(rng) * 6.28});
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      double v = 0.0;
      for (const Wave& w : waves)
        v += w.amplitude *
             std::sin(6.28318 * (w.fx * c / std::max(cols, 2) + w.fy * r / std::max(rows, 2)) +
                      w.phase);
      u[static_cast<std::size_t>(r) * cols + c] = static_cast<float>(v);
    }
  return u;
}

// max |(a − mean a) − (b − mean b)| / (max b − min b)
double relative_error_up_to_constant(const std::vector<float>& a, const std::vector<float>& b) {
  const double mean_a = std::accumulate(a.begin(), a.end(), 0.0) / a.size();
  const double mean_b = std::accumulate(b.begin(), b.end(), 0.0) / b.size();
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs((a[i] - mean_a) - (b[i] - mean_b)));
  const auto [lo, hi] = std::minmax_element(b.begin(), b.end());
  return worst / std::max(1e-30, static_cast<double>(*hi - *lo));
}

void expect_recovers(int rows, int cols, unsigned seed, int threads) {
  const std::vector<float> u = smooth_field(rows, cols, seed);
  const auto g = forward_gradient(rows, cols, u);
  ASSERT_TRUE(g);
  const auto div = divergence(*g);
  ASSERT_TRUE(div);
  const auto solved = solve_poisson_neumann(rows, cols, *div, {.threads = threads});
  ASSERT_TRUE(solved) << solved.error().to_string();
  ASSERT_EQ(solved->size(), u.size());
  EXPECT_LT(relative_error_up_to_constant(*solved, u), 1e-4) << rows << "x" << cols;
  const double mean = std::accumulate(solved->begin(), solved->end(), 0.0) / solved->size();
  EXPECT_NEAR(mean, 0.0, 1e-4);
}

TEST(PoissonNeumann, RecoversSmoothFieldUpToConstantOnOddEvenAndDegenerateSizes) {
  const int sizes[][2] = {{1, 64}, {64, 1}, {1, 97},  {97, 1},  {7, 5},
                          {5, 7},  {2, 2},  {13, 31}, {64, 48}, {640, 480}};
  unsigned seed = 1;
  for (const auto& s : sizes)
    for (int threads : {1, 2}) expect_recovers(s[0], s[1], seed++, threads);
}

TEST(PoissonNeumann, RecoversRandomFieldsOfRandomSizes) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> size(1, 90);
  for (int trial = 0; trial < 20; ++trial) expect_recovers(size(rng), size(rng), 100 + trial, 0);
}

TEST(PoissonNeumann, SingleSampleGivesZero) {
  const auto solved = solve_poisson_neumann(1, 1, std::vector<float>{0.0f});
  ASSERT_TRUE(solved);
  EXPECT_EQ(solved->at(0), 0.0f);
}

TEST(PoissonNeumann, ConstantComponentOfTheRightHandSideIsDropped) {
  // div of any gradient sums to 0; adding a constant c to it must change nothing.
  const int rows = 9, cols = 11;
  const std::vector<float> u = smooth_field(rows, cols, 7);
  auto div = divergence(*forward_gradient(rows, cols, u));
  const auto clean = solve_poisson_neumann(rows, cols, *div);
  for (float& d : *div) d += 0.25f;
  const auto shifted = solve_poisson_neumann(rows, cols, *div);
  ASSERT_TRUE(clean && shifted);
  for (std::size_t i = 0; i < clean->size(); ++i) EXPECT_NEAR((*clean)[i], (*shifted)[i], 1e-5);
}

TEST(PoissonNeumann, RepeatedAndConcurrentSolvesAgree) {
  const int rows = 33, cols = 20;
  const auto div = divergence(*forward_gradient(rows, cols, smooth_field(rows, cols, 3)));
  const auto first = solve_poisson_neumann(rows, cols, *div, {.threads = 1});
  std::vector<std::vector<float>> results(4);
  {
    std::vector<std::jthread> pool;
    for (int t = 0; t < 4; ++t)
      pool.emplace_back(
          [&, t] { results[t] = *solve_poisson_neumann(rows, cols, *div, {.threads = 1}); });
  }
  for (const auto& r : results) EXPECT_EQ(r, *first);
}

TEST(PoissonNeumann, MeasuredPlansGiveTheSameSolution) {
  const int rows = 24, cols = 36;
  const std::vector<float> u = smooth_field(rows, cols, 21);
  const auto div = divergence(*forward_gradient(rows, cols, u));
  ASSERT_EQ(fft_planning(), FftPlanning::estimate);  // the default
  const auto estimated = solve_poisson_neumann(rows, cols, *div);
  set_fft_planning(FftPlanning::measure);
  const auto measured = solve_poisson_neumann(rows, cols, *div);
  set_fft_planning(FftPlanning::estimate);
  ASSERT_TRUE(estimated && measured);
  EXPECT_LT(relative_error_up_to_constant(*measured, u), 1e-4);
  for (std::size_t i = 0; i < u.size(); ++i) EXPECT_NEAR((*measured)[i], (*estimated)[i], 1e-5);
}

TEST(ForwardGradient, MatchesDefinitionAndDivergenceIsItsNegativeAdjoint) {
  const int rows = 6, cols = 5;
  const std::vector<float> u = smooth_field(rows, cols, 11);
  const std::vector<float> v = smooth_field(rows, cols, 12);
  const auto gu = forward_gradient(rows, cols, u);
  ASSERT_TRUE(gu);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * cols + c;
      EXPECT_EQ(gu->gx[i], c + 1 < cols ? u[i + 1] - u[i] : 0.0f);
      EXPECT_EQ(gu->gy[i], r + 1 < rows ? u[i + cols] - u[i] : 0.0f);
    }
  // <∇u, ∇v> = −<u, div ∇v>
  const auto gv = forward_gradient(rows, cols, v);
  const auto div_v = divergence(*gv);
  double lhs = 0.0, rhs = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    lhs += double(gu->gx[i]) * gv->gx[i] + double(gu->gy[i]) * gv->gy[i];
    rhs -= double(u[i]) * (*div_v)[i];
  }
  EXPECT_NEAR(lhs, rhs, 1e-4 * std::max(1.0, std::abs(lhs)));
}

TEST(PoissonNeumann, BadInputIsAnInvalidArgument) {
  const std::vector<float> four(4, 0.0f);
  EXPECT_EQ(solve_poisson_neumann(0, 4, {}).error().code, ErrorCode::invalid_argument);
  EXPECT_EQ(solve_poisson_neumann(3, 2, four).error().code, ErrorCode::invalid_argument);
  EXPECT_EQ(solve_poisson_neumann(2, 2, four, {.threads = -1}).error().field, "threads");
  std::vector<float> nan = four;
  nan[2] = std::nanf("");
  EXPECT_EQ(solve_poisson_neumann(2, 2, nan).error().code, ErrorCode::invalid_argument);
  EXPECT_EQ(forward_gradient(2, 3, four).error().code, ErrorCode::invalid_argument);
  GradientField bad{2, 2, four, std::vector<float>(3)};
  EXPECT_EQ(divergence(bad).error().code, ErrorCode::invalid_argument);
}

}  // namespace
}  // namespace basso
