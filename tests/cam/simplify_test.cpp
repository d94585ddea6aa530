// Simplification within a chord tolerance that never goes below the CL at any sample it passes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "basso/cam/strategy/path_simplify.h"

namespace basso::cam {
namespace {

// z of the simplified polyline at sample k.
double line_z(const std::vector<double>& s, const std::vector<double>& z,
              const std::vector<int>& kept, int k) {
  for (std::size_t i = 0; i + 1 < kept.size(); ++i) {
    const int a = kept[i], b = kept[i + 1];
    if (k >= a && k <= b) return z[a] + (z[b] - z[a]) * (s[k] - s[a]) / (s[b] - s[a]);
  }
  ADD_FAILURE() << "sample " << k << " not covered";
  return 0;
}

void expect_valid(const std::vector<double>& s, const std::vector<double>& z, double tol) {
  const auto kept = simplify_above_floor(s, z, tol);
  ASSERT_FALSE(kept.empty());
  EXPECT_EQ(kept.front(), 0);
  EXPECT_EQ(kept.back(), static_cast<int>(s.size()) - 1);
  for (std::size_t i = 1; i < kept.size(); ++i) EXPECT_LT(kept[i - 1], kept[i]);
  for (int k = 0; k < static_cast<int>(s.size()); ++k) {
    const double lz = line_z(s, z, kept, k);
    EXPECT_GE(lz, z[k] - 1e-9) << "below the CL at sample " << k;
    EXPECT_LE(lz, z[k] + tol + 1e-9) << "beyond the chord tolerance at sample " << k;
  }
}

TEST(SimplifyAboveFloor, RandomProfilesStayBetweenFloorAndTolerance) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 400);
    std::vector<double> s(n), z(n);
    double slope = 0, zz = 0;
    for (int k = 0; k < n; ++k) {
      s[k] = 0.1 * k;
      slope += 0.05 * u(rng);
      if (trial % 3 == 0)
        zz = 0.3 * u(rng);  // rough noise
      else
        zz += 0.1 * slope;  // smooth relief
      z[k] = zz;
    }
    for (double tol : {0.0, 0.001, 0.01, 0.1}) expect_valid(s, z, tol);
  }
}

// The band version: every sample crossed (and every vertex) lies in [z_k, z_k + tol].
void expect_in_band(const std::vector<double>& s, const std::vector<double>& z, double tol) {
  const auto v = simplify_in_band(s, z, tol);
  ASSERT_GE(v.size(), 1u);
  EXPECT_EQ(v.front().index, 0);
  EXPECT_EQ(v.back().index, static_cast<int>(s.size()) - 1);
  for (std::size_t i = 1; i < v.size(); ++i) {
    ASSERT_LT(v[i - 1].index, v[i].index);
    for (int k = v[i - 1].index; k <= v[i].index; ++k) {
      const double u = (s[k] - s[v[i - 1].index]) / (s[v[i].index] - s[v[i - 1].index]);
      const double lz = v[i - 1].z + u * (v[i].z - v[i - 1].z);
      EXPECT_GE(lz, z[k] - 1e-9) << "below the CL at sample " << k;
      EXPECT_LE(lz, z[k] + tol + 1e-9) << "beyond the tolerance at sample " << k;
    }
  }
}

TEST(SimplifyInBand, RandomProfilesStayInTheBandAndBeatTheFloorVersion) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::size_t band_vertices = 0, floor_vertices = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + static_cast<int>(rng() % 400);
    std::vector<double> s(n), z(n);
    double slope = 0, zz = 0;
    for (int k = 0; k < n; ++k) {
      s[k] = 0.1 * k;
      slope += 0.05 * u(rng);
      if (trial % 3 == 0)
        zz = 0.3 * u(rng);
      else
        zz += 0.1 * slope;
      z[k] = zz;
    }
    for (double tol : {0.0, 0.001, 0.01, 0.1}) expect_in_band(s, z, tol);
    band_vertices += simplify_in_band(s, z, 0.01).size();
    floor_vertices += simplify_above_floor(s, z, 0.01).size();
  }
  EXPECT_LT(band_vertices, floor_vertices);
}

TEST(SimplifyInBand, BridgesAHillThatTheFloorVersionMustSampleEverywhere) {
  std::vector<double> s, z;
  for (int k = 0; k <= 40; ++k)
    s.push_back(0.1 * k), z.push_back(-0.02 * (k - 20) * (k - 20) * 0.01);
  EXPECT_EQ(simplify_above_floor(s, z, 0.01).size(), 41u);  // every chord of a hill dips below it
  EXPECT_LT(simplify_in_band(s, z, 0.01).size(), 12u);
  expect_in_band(s, z, 0.01);
}

TEST(SimplifyAboveFloor, StraightLineKeepsOnlyItsEnds) {
  std::vector<double> s, z;
  for (int k = 0; k < 100; ++k) s.push_back(0.1 * k), z.push_back(-0.02 * k);
  EXPECT_EQ(simplify_above_floor(s, z, 0.01), (std::vector<int>{0, 99}));
}

TEST(SimplifyAboveFloor, KeepsTheTipOfAPeakButCutsAcrossAValley) {
  // A peak must be kept (any chord across it dips below the CL); a shallow valley within the
  // tolerance is bridged (the chord passes above the CL there, never below).
  std::vector<double> s{0, 1, 2, 3, 4}, peak{0, 0.5, 1, 0.5, 0},
      valley{0, -0.004, -0.008, -0.004, 0};
  const auto kp = simplify_above_floor(s, peak, 0.01);
  EXPECT_NE(std::find(kp.begin(), kp.end(), 2), kp.end());
  EXPECT_EQ(simplify_above_floor(s, valley, 0.01), (std::vector<int>{0, 4}));
  EXPECT_EQ(simplify_above_floor(s, valley, 0.001), (std::vector<int>{0, 2, 4}));  // its two flanks
}

TEST(SimplifyAboveFloor, TinyInputs) {
  EXPECT_TRUE(simplify_above_floor({}, {}, 0.01).empty());
  std::vector<double> one{0}, z{1};
  EXPECT_EQ(simplify_above_floor(one, z, 0.01), (std::vector<int>{0}));
}

// On a hill z = -a (s - s0)^2 a line stays within the band [z, z + t] over at most 2 sqrt(t / a)
// of travel, so 100 mm with a = 0.01 /mm, t = 0.01 mm needs at least 50 segments; the greedy
// with free vertex heights (at samples only) uses at most one more.
TEST(SimplifyInBand, NearlyTheLeastSegmentsOnAParabola) {
  std::vector<double> s, z;
  for (int k = 0; k <= 1000; ++k)
    s.push_back(0.1 * k), z.push_back(-0.01 * (0.1 * k - 50) * (0.1 * k - 50));
  const auto v = simplify_in_band(s, z, 0.01);
  EXPECT_GE(v.size() - 1, 50u);
  EXPECT_LE(v.size() - 1, 51u);
  expect_in_band(s, z, 0.01);
}

}  // namespace
}  // namespace basso::cam
