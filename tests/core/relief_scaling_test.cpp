// The photograph-oriented parts of make_bas_relief (issue 12): robust depth scaling against the
// thesis's min/max, the knee that makes alpha_ratio matter, pre-smoothing and the noise floor,
// the tool-aware closing's geometry, and that the thesis stays reachable (wang2011_options).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "basso/core/bas_relief.h"
#include "core/bas_relief_fixtures.h"

namespace basso {
namespace {

using testing_fixtures::detail_energy;
using testing_fixtures::dome_with_bumps;

Heightfield relief(const GrayImage& image, const BasReliefOptions& options) {
  auto result = make_bas_relief(image, options);
  EXPECT_TRUE(result) << result.error().to_string();
  return result ? *result : Heightfield{};
}

// A gentle dome with one narrow bright line: the line's edges are the "spikes" of the issue.
GrayImage dome_with_a_line(int n) {
  GrayImage image(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double x = (c - n / 2.0) / n, y = (r - n / 2.0) / n;
      image.at(r, c) = static_cast<float>(0.3 + 0.2 * std::cos(3.0 * std::hypot(x, y)) +
                                          0.02 * std::sin(c * 0.7) * std::sin(r * 0.5) +
                                          (c == n / 3 ? 0.5 : 0.0));
    }
  return image;
}

// Depth spanned by the central 98 % of the samples, as a fraction of the depth.
double central_span(const Heightfield& h, double depth) {
  std::vector<float> z = h.heights;
  std::sort(z.begin(), z.end());
  return (z[z.size() * 99 / 100] - z[z.size() / 100]) / depth;
}

TEST(ReliefScaling, RobustScalingSpendsTheDepthOnTheBulkNotOnEdgeSpikes) {
  const GrayImage image = dome_with_a_line(128);
  BasReliefOptions thesis = wang2011_options();
  thesis.depth_mm = 2.5;
  thesis.gamma = 1.0;
  BasReliefOptions robust = thesis;
  robust.scaling = DepthScaling::robust;
  const Heightfield a = relief(image, thesis), b = relief(image, robust);
  const double span_min_max = central_span(a, 2.5), span_robust = central_span(b, 2.5);
  RecordProperty("central_span_min_max", std::to_string(span_min_max));
  RecordProperty("central_span_robust", std::to_string(span_robust));
  EXPECT_LT(span_min_max, 0.6);  // the line's spikes set the min/max scale
  EXPECT_GT(span_robust, 0.85);  // the central samples spread over [5 %, 95 %] of the depth
  // Extremes stay exact: the highest sample at the stock top, the lowest at −depth.
  const HeightRange range = height_range(b);
  EXPECT_EQ(range.max, 0.0f);
  EXPECT_EQ(range.min, -2.5f);
}

TEST(ReliefScaling, RobustScalingIsMonotoneInTheReconstructedRelief) {
  // Same reconstruction, two maps: robust must keep the order of every pair of samples.
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  GrayImage image(40, 50);
  for (float& v : image.values) v = u(rng);
  BasReliefOptions a = wang2011_options();
  a.gamma = 1.0;
  BasReliefOptions b = a;
  b.scaling = DepthScaling::robust;
  b.tail_percent = 10.0;
  const Heightfield ha = relief(image, a), hb = relief(image, b);
  std::vector<std::size_t> order(ha.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return ha.heights[i] < ha.heights[j]; });
  for (std::size_t k = 1; k < order.size(); ++k)
    ASSERT_LE(hb.heights[order[k - 1]], hb.heights[order[k]] + 1e-6f) << k;
}

TEST(ReliefScaling, AlphaRatioChangesTheReliefWithTheKneeAndOnlyScalesWithoutIt) {
  // Thesis attenuation: α^(1−β) is one factor on every gradient, cancelled by the scaling —
  // heightmaps equal up to float rounding of the powers and the Poisson solve's FFTs, which its
  // lowest modes amplify: measured 0.035 % of the depth in the Release build (FMA) and 0.18 % in
  // the sanitizer build (no FMA); bound 0.5 %. With the knee (default) α decides which gradients
  // are compressed, so the relief changes: by at least 2 % (measured 3.6 %).
  const GrayImage image = dome_with_bumps(96, 96, true);
  auto worst_difference = [&](BasReliefOptions o, double a1, double a2) {
    o.alpha_ratio = a1;
    const Heightfield h1 = relief(image, o);
    o.alpha_ratio = a2;
    const Heightfield h2 = relief(image, o);
    double worst = 0;
    for (std::size_t i = 0; i < h1.size(); ++i)
      worst = std::max(worst, double(std::fabs(h1.heights[i] - h2.heights[i])));
    return worst;
  };
  EXPECT_LT(worst_difference(wang2011_options(), 0.01, 10.0), 5e-3 * 5.0);
  EXPECT_GT(worst_difference(BasReliefOptions{}, 0.1, 3.0), 0.02 * 5.0);
}

TEST(ReliefScaling, GammaAboveOneLiftsTheMiddleLevels) {
  const GrayImage image = dome_with_bumps(64, 64, false);
  BasReliefOptions flat, round;
  round.gamma = 2.5;
  auto mean = [](const Heightfield& h) {
    return std::accumulate(h.heights.begin(), h.heights.end(), 0.0) / h.size();
  };
  EXPECT_GT(mean(relief(image, round)), mean(relief(image, flat)) + 0.2);
}

TEST(ReliefScaling, PresmoothingAndNoiseFloorCalmSensorNoiseAgainstAnEdge) {
  // A step from 0.3 to 0.7 under Gaussian noise (σ = 0.01): the relief's noise in the flat halves,
  // relative to the step's height in the relief, falls with pre-smoothing and with the noise floor.
  GrayImage noisy(96, 96);
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  for (int r = 0; r < 96; ++r)
    for (int c = 0; c < 96; ++c) noisy.at(r, c) = (c < 48 ? 0.3f : 0.7f) + noise(rng);
  auto noise_to_step = [&](const BasReliefOptions& o) {
    const Heightfield h = relief(noisy, o);
    double mean[2] = {0, 0}, sq[2] = {0, 0};
    int n[2] = {0, 0};
    for (int r = 16; r < 80; ++r)
      for (int c = 8; c < 88; ++c) {
        if (c > 36 && c < 60) continue;  // away from the edge
        const int side = c >= 48;
        mean[side] += h.at(r, c), sq[side] += double(h.at(r, c)) * h.at(r, c), ++n[side];
      }
    double spread = 0;
    for (int k = 0; k < 2; ++k) {
      mean[k] /= n[k];
      spread += std::sqrt(sq[k] / n[k] - mean[k] * mean[k]) / 2;
    }
    return spread / std::fabs(mean[1] - mean[0]);
  };
  BasReliefOptions none;
  none.presmooth_sigma_px = 0.0;
  none.edge_presmooth = false;
  none.noise_floor_factor = 0.0;
  BasReliefOptions smooth = none, floor = none;
  smooth.presmooth_sigma_px = 1.5;
  floor.noise_floor_factor = 2.0;
  const double e_none = noise_to_step(none), e_smooth = noise_to_step(smooth),
               e_floor = noise_to_step(floor);
  RecordProperty(
      "noise_to_step_none_smooth_floor",
      std::to_string(e_none) + " " + std::to_string(e_smooth) + " " + std::to_string(e_floor));
  EXPECT_LT(e_smooth, 0.7 * e_none);
  EXPECT_LT(e_floor, 0.7 * e_none);
}

TEST(ReliefScaling, PreSmoothingIsInPicturePixels) {
  // picture_scale s makes the Gaussian pre-smoothing σ·s grid samples: the relief of a picture
  // enlarged 2.5× with σ = 0.8 picture pixels is the relief with σ = 2 samples at scale 1, to
  // float rounding; a shrunk picture (s < 1) keeps σ in samples; and the scale changes nothing
  // where there is no Gaussian (σ = 0, the thesis, or linear and depth mode).
  const GrayImage image = dome_with_a_line(64);
  BasReliefOptions enlarged, direct;
  enlarged.presmooth_sigma_px = 0.8;
  enlarged.picture_scale = 2.5;
  direct.presmooth_sigma_px = 2.0;
  const Heightfield a = relief(image, enlarged), b = relief(image, direct);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a.heights[i], b.heights[i], 1e-5) << i;
  BasReliefOptions unscaled = enlarged;
  unscaled.picture_scale = 1.0;
  const Heightfield u = relief(image, unscaled);
  double change = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    change = std::max(change, double(std::fabs(u.heights[i] - a.heights[i])));
  EXPECT_GT(change, 0.01 * enlarged.depth_mm);  // the scale does something
  BasReliefOptions shrunk = unscaled;
  shrunk.picture_scale = 0.25;
  EXPECT_EQ(relief(image, shrunk).heights, u.heights);
  for (const BasReliefOptions& o : {wang2011_options(), wang2011_options(ReliefMode::depth)}) {
    BasReliefOptions scaled = o;
    scaled.picture_scale = 3.0;
    EXPECT_EQ(relief(image, scaled).heights, relief(image, o).heights);
  }
  BasReliefOptions linear, linear_scaled;
  linear.mode = linear_scaled.mode = ReliefMode::linear;
  linear_scaled.picture_scale = 3.0;
  EXPECT_EQ(relief(image, linear_scaled).heights, relief(image, linear).heights);
}

TEST(ReliefScaling, ToolAwareReliefIsClosedUnderTheBall) {
  // A relief made for a 1.5 mm ball has no hollow the ball's paraboloid cannot fill: at every
  // sample, a paraboloid of radius R touching it from above stays above the surface. Checked the
  // direct way: the closing of the result changes no sample by more than 0.2 % of the depth. It
  // still spans the whole depth.
  const GrayImage image = dome_with_a_line(48);
  BasReliefOptions o;
  o.depth_mm = 3.0;
  o.pitch_mm = 0.1;
  o.tool_radius_mm = 1.5;
  const Heightfield h = relief(image, o);
  const HeightRange range = height_range(h);
  EXPECT_EQ(range.max, 0.0f);
  EXPECT_NEAR(range.min, -3.0f, 1e-4);
  // Brute force over the whole grid (the closing is taken inside the grid's borders).
  const double a = o.pitch_mm * o.pitch_mm / (2 * o.tool_radius_mm);  // mm per squared sample
  std::vector<double> dilated(h.size());
  for (int r = 0; r < h.rows; ++r)
    for (int c = 0; c < h.cols; ++c) {
      double best = -1e9;
      for (int rr = 0; rr < h.rows; ++rr)
        for (int cc = 0; cc < h.cols; ++cc)
          best = std::max(best, h.at(rr, cc) - a * ((rr - r) * (rr - r) + (cc - c) * (cc - c)));
      dilated[h.index(r, c)] = best;
    }
  double worst = 0;
  for (int r = 0; r < h.rows; ++r)
    for (int c = 0; c < h.cols; ++c) {
      double closed = 1e9;
      for (int rr = 0; rr < h.rows; ++rr)
        for (int cc = 0; cc < h.cols; ++cc)
          closed = std::min(
              closed, dilated[h.index(rr, cc)] + a * ((rr - r) * (rr - r) + (cc - c) * (cc - c)));
      worst = std::max(worst, closed - h.at(r, c));
    }
  EXPECT_LT(worst, 0.002 * 3.0);
}

TEST(ReliefScaling, ThesisSettingsAreReachable) {
  const BasReliefOptions t = wang2011_options(ReliefMode::depth);
  EXPECT_EQ(t.mode, ReliefMode::depth);
  EXPECT_EQ(t.scaling, DepthScaling::min_max);
  EXPECT_TRUE(t.boost_weak_gradients);
  EXPECT_EQ(t.alpha_ratio, 0.1);
  EXPECT_EQ(t.gamma, 2.5);
  EXPECT_EQ(t.presmooth_sigma_px, 0.0);
  EXPECT_EQ(t.noise_floor_factor, 0.0);
  EXPECT_EQ(t.tool_radius_mm, 0.0);
  EXPECT_EQ(t.base_gain, 1.0);
  EXPECT_FALSE(t.edge_presmooth);
  EXPECT_TRUE(validate(t));
}

TEST(ReliefScaling, BaseCompressionKeepsTheDetailAndShrinksTheBroadForms) {
  // Broad light (a ramp of 0.6 across the picture) carrying small bumps: keeping 30 % of the base
  // (the heat-kernel blur at σ = 32 px) gives the bumps more of the depth — more fine-detail
  // energy, each relief on its own range — and base_gain = 1 is exactly the relief without it.
  GrayImage image(128, 128);
  for (int r = 0; r < 128; ++r)
    for (int c = 0; c < 128; ++c)
      image.at(r, c) =
          static_cast<float>(0.2 + 0.6 * c / 127.0 + 0.03 * std::sin(c * 0.9) * std::sin(r * 0.7));
  BasReliefOptions plain;
  plain.depth_mm = 2.0;
  plain.scaling = DepthScaling::min_max;  // the depth scale set by the whole relief
  BasReliefOptions off = plain, compressed = plain;
  off.base_sigma_px = 8.0;  // the scale alone changes nothing while base_gain = 1
  compressed.base_gain = 0.3;
  const Heightfield a = relief(image, plain), b = relief(image, off), c = relief(image, compressed);
  EXPECT_EQ(a.heights, b.heights);
  const double detail_plain = detail_energy(a, 8, 2.0),
               detail_compressed = detail_energy(c, 8, 2.0);
  RecordProperty("detail_plain_compressed",
                 std::to_string(detail_plain) + " " + std::to_string(detail_compressed));
  EXPECT_GT(detail_compressed, 1.2 * detail_plain);
  const HeightRange range = height_range(c);
  EXPECT_EQ(range.max, 0.0f);
  EXPECT_NEAR(range.min, -2.0f, 1e-5);
}

}  // namespace
}  // namespace basso
