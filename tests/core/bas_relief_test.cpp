// Gradient-domain bas relief (basso/core/bas_relief.h, Wang 2011 ch. 3): the fused, threaded
// pipeline against a plain step-by-step reference, depth range, flat and masked inputs, the
// noise guard, silhouettes in depth mode, detail preservation against linear scaling, and bad
// options. Shared fixtures (scenes, reference, detail energy) live in bas_relief_fixtures.h.

#include "basso/core/bas_relief.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/bas_relief_fixtures.h"

namespace basso {
namespace {

using testing_fixtures::detail_energy;
using testing_fixtures::dome_with_bumps;
using testing_fixtures::reference_relief;

Heightfield relief(const GrayImage& image, const BasReliefOptions& options = {}) {
  auto result = make_bas_relief(image, options);
  EXPECT_TRUE(result) << result.error().to_string();
  return result ? *result : Heightfield{};
}

GrayImage random_image(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  GrayImage image(rows, cols);
  for (float& v : image.values) v = uniform(rng);
  return image;
}

TEST(BasRelief, FusedPipelineMatchesStepByStepReference) {
  const GrayImage scene = dome_with_bumps(70, 90, /*with_block=*/true);
  const GrayImage noisy = random_image(31, 17, 5);
  GrayImage masked_image = dome_with_bumps(40, 50, false);
  masked_image.mask.assign(masked_image.size(), 1);
  for (int r = 0; r < masked_image.rows; ++r)
    for (int c = 0; c < 12; ++c) masked_image.mask[masked_image.index(r, c)] = 0;
  const GrayImage& masked = masked_image;
  // Images smaller than the Gaussian (radius 6 and 15 px): the reflected borders wrap repeatedly.
  const GrayImage row = random_image(1, 40, 6), column = random_image(40, 1, 7),
                  tiny = random_image(2, 3, 8);
  for (const ReliefMode mode : {ReliefMode::gradient, ReliefMode::depth, ReliefMode::linear}) {
    for (const GrayImage* image : {&scene, &noisy, &masked, &row, &column, &tiny}) {
      for (const double sigma : {2.0, 5.0}) {
        BasReliefOptions options = wang2011_options(mode);  // the reference is the thesis
        options.sigma_px = sigma;
        options.invert = sigma > 3.0;
        options.depth_mm = 3.0;
        const Heightfield fast = relief(*image, options);
        const std::vector<float> slow = reference_relief(*image, options);
        ASSERT_EQ(fast.heights.size(), slow.size());
        double worst = 0.0;
        for (std::size_t i = 0; i < slow.size(); ++i)
          worst = std::max(worst, std::abs(double(fast.heights[i]) - slow[i]));
        EXPECT_LT(worst, 2e-3 * options.depth_mm)
            << "mode " << static_cast<int>(mode) << " sigma " << sigma << " " << image->rows;
      }
    }
  }
}

TEST(BasRelief, SpansExactlyTheRequestedDepth) {
  for (const ReliefMode mode : {ReliefMode::gradient, ReliefMode::depth, ReliefMode::linear}) {
    for (const double depth : {0.5, 5.0, 12.0}) {
      BasReliefOptions options;
      options.mode = mode;
      options.depth_mm = depth;
      options.pitch_mm = 0.25;
      const GrayImage image = random_image(48, 37, static_cast<unsigned>(depth * 10));
      const Heightfield h = relief(image, options);
      const HeightRange range = height_range(h);
      EXPECT_FLOAT_EQ(range.max, 0.0f);
      EXPECT_NEAR(range.min, -depth, 0.01 * depth);
      EXPECT_EQ(h.rows, 48);
      EXPECT_EQ(h.cols, 37);
      EXPECT_EQ(h.pitch_mm, 0.25);
    }
  }
}

TEST(BasRelief, ConstantImageGivesFlatReliefAtStockTopNotNaN) {
  for (const ReliefMode mode : {ReliefMode::gradient, ReliefMode::depth, ReliefMode::linear}) {
    for (const auto& [rows, cols] : {std::pair{1, 1}, {1, 40}, {40, 1}, {33, 20}}) {
      BasReliefOptions options;
      options.mode = mode;
      const Heightfield h = relief(GrayImage(rows, cols, 0.37f), options);
      for (float z : h.heights) EXPECT_EQ(z, 0.0f);
    }
  }
}

TEST(BasRelief, BackgroundIsExactlyAtTheBaseLevel) {
  GrayImage image = dome_with_bumps(64, 80, false);
  image.mask.assign(image.size(), 0);
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c)
      if (std::hypot(r - 30.0, c - 45.0) < 25.0) image.mask[image.index(r, c)] = 1;
  for (const ReliefMode mode : {ReliefMode::gradient, ReliefMode::depth, ReliefMode::linear}) {
    BasReliefOptions options;
    options.mode = mode;
    options.depth_mm = 4.0;
    const Heightfield h = relief(image, options);
    EXPECT_EQ(h.mask, image.mask);
    for (std::size_t i = 0; i < h.size(); ++i)
      if (image.mask[i] == 0) {
        EXPECT_EQ(h.heights[i], -4.0f);
      }
    const HeightRange part = height_range(h);  // over the mask only
    EXPECT_FLOAT_EQ(part.max, 0.0f);
    EXPECT_NEAR(part.min, -4.0, 0.04);
  }
  // A flat part (a plain silhouette) stands at the stock top above the base.
  GrayImage flat(10, 10, 0.5f);
  flat.mask.assign(flat.size(), 0);
  flat.mask[flat.index(4, 4)] = flat.mask[flat.index(4, 5)] = 1;
  const Heightfield h = relief(flat);
  for (std::size_t i = 0; i < h.size(); ++i) EXPECT_EQ(h.heights[i], flat.mask[i] ? 0.0f : -5.0f);
}

TEST(BasRelief, NoiseGuardZeroesGradientsBelowTheThreshold) {
  // A ramp rising 5e-6 per pixel (below the default 1e-5 guard) is flat; one 8-bit gray step per
  // pixel is kept and gives the full depth.
  GrayImage faint(20, 30), steps(20, 30);
  for (int r = 0; r < 20; ++r)
    for (int c = 0; c < 30; ++c) {
      faint.at(r, c) = 0.5f + 5e-6f * c;
      steps.at(r, c) = static_cast<float>(c) / 255.0f;
    }
  for (float z : relief(faint).heights) EXPECT_EQ(z, 0.0f);
  const HeightRange range = height_range(relief(steps));
  EXPECT_FLOAT_EQ(range.max, 0.0f);
  EXPECT_NEAR(range.min, -5.0, 0.05);
  // A guard far below float noise still gives finite heights (no 0/0, no overflow).
  BasReliefOptions tiny;
  tiny.noise_threshold = 1e-12;
  for (float z : relief(faint, tiny).heights) EXPECT_TRUE(std::isfinite(z));
  // One gradient of 2e-18 in a black image with a tiny α (α² ≈ 1e-55, below float range): the
  // attenuation works in logs, so the relief is finite and spans the depth (thesis settings: no
  // pre-smoothing or noise floor to spread or fade the lone speck).
  GrayImage speck(100, 100, 0.0f);
  speck.at(50, 50) = 2e-18f;
  BasReliefOptions tiny_alpha = wang2011_options();
  tiny_alpha.noise_threshold = 1e-19;
  tiny_alpha.alpha_ratio = 1e-6;
  const Heightfield h = relief(speck, tiny_alpha);
  for (float z : h.heights) ASSERT_TRUE(std::isfinite(z));
  EXPECT_NEAR(height_range(h).min, -5.0, 0.05);
}

TEST(BasRelief, DepthModeRemovesSilhouettesBeforeIntegration) {
  // Two flat levels with a jump: in depth mode the jump is a silhouette, so nothing is left.
  GrayImage step(16, 24, 0.2f);
  for (int r = 0; r < 16; ++r)
    for (int c = 12; c < 24; ++c) step.at(r, c) = 0.9f;
  BasReliefOptions depth;
  depth.mode = ReliefMode::depth;
  for (float z : relief(step, depth).heights) EXPECT_EQ(z, 0.0f);
  const HeightRange picture = height_range(relief(step));  // gradient mode keeps the edge
  EXPECT_NEAR(picture.min, -5.0, 0.05);
}

TEST(BasRelief, InvertEqualsTheNegatedImage) {
  const GrayImage image = random_image(25, 19, 9);
  GrayImage negative = image;
  for (float& v : negative.values) v = 1.0f - v;
  for (const ReliefMode mode : {ReliefMode::gradient, ReliefMode::linear}) {
    BasReliefOptions inverted;
    inverted.mode = mode;
    inverted.invert = true;
    BasReliefOptions plain;
    plain.mode = mode;
    const Heightfield a = relief(image, inverted), b = relief(negative, plain);
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a.heights[i], b.heights[i], 1e-3);
  }
}

TEST(BasRelief, ThreadCountDoesNotChangeTheResult) {
  const GrayImage image = dome_with_bumps(200, 300, true);
  BasReliefOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const Heightfield a = relief(image, one), b = relief(image, two);
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a.heights[i], b.heights[i], 1e-4);
}

// The pooled buffers are uninitialised scratch: a relief made from fresh buffers after
// release_relief_buffers() is the same, sample for sample, as one made from reused ones.
TEST(BasRelief, ReleasingTheKeptBuffersChangesNoResult) {
  const GrayImage image = dome_with_bumps(150, 170, true);
  const Heightfield warm = relief(image, {});
  const Heightfield reused = relief(image, {});
  release_relief_buffers();
  const Heightfield fresh = relief(image, {});
  EXPECT_EQ(warm.heights, reused.heights);
  EXPECT_EQ(warm.heights, fresh.heights);
}

TEST(BasRelief, ConcurrentCallsGiveTheSerialResult) {
  const GrayImage a = dome_with_bumps(120, 90, true), b = random_image(64, 77, 4);
  BasReliefOptions depth;
  depth.mode = ReliefMode::depth;
  const Heightfield expected_a = relief(a, depth), expected_b = relief(b);
  std::vector<Heightfield> got(6);
  {
    std::vector<std::jthread> pool;
    pool.reserve(got.size());
    for (std::size_t t = 0; t < got.size(); ++t)
      pool.emplace_back([&, t] { got[t] = t % 2 ? relief(b) : relief(a, depth); });
  }
  for (std::size_t t = 0; t < got.size(); ++t) {
    const Heightfield& expected = t % 2 ? expected_b : expected_a;
    ASSERT_EQ(got[t].size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i)
      ASSERT_NEAR(got[t].heights[i], expected.heights[i], 1e-5);
  }
}

TEST(BasRelief, BilateralPreSmoothingCalmsNoiseButKeepsTheRange) {
  GrayImage noisy = dome_with_bumps(60, 60, false);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  for (float& v : noisy.values) v += noise(rng);
  // Thesis settings: no Gaussian pre-smoothing already calming the noise, min/max scaling.
  BasReliefOptions smoothed = wang2011_options();
  smoothed.bilateral = true;
  smoothed.bilateral_sigma_space_px = 3.0;  // a 60-pixel picture: a reach of 3 (default 6)
  const Heightfield rough = relief(noisy, wang2011_options()), calm = relief(noisy, smoothed);
  EXPECT_NEAR(height_range(calm).min, -5.0, 0.05);
  EXPECT_LT(detail_energy(calm, 4, 1.0), 0.8 * detail_energy(rough, 4, 1.0));
}

TEST(BasRelief, DepthModeKeepsFineDetailThatLinearScalingLoses) {
  // A raised block (walls: a depth jump of 0.6 of the range) carrying a smooth dome and small
  // bumps, compressed to 2 % of its depth: 100 mm of scene into 2 mm of relief.
  const GrayImage scene = dome_with_bumps(256, 256, /*with_block=*/true);
  BasReliefOptions depth_mode;
  depth_mode.mode = ReliefMode::depth;
  depth_mode.depth_mm = 2.0;
  BasReliefOptions linear = depth_mode;
  linear.mode = ReliefMode::linear;
  const double gradient_energy = detail_energy(relief(scene, depth_mode), 56, 2.0);
  const double linear_energy = detail_energy(relief(scene, linear), 56, 2.0);
  RecordProperty("detail_ratio", std::to_string(gradient_energy / linear_energy));
  EXPECT_GE(gradient_energy, 3.0 * linear_energy)
      << "gradient " << gradient_energy << " linear " << linear_energy;
}

TEST(BasRelief, UnsharpSigmaOnADomeWithoutJumps) {
  // docs/relief.md quotes these ratios (gradient vs linear detail energy for σ = 2, 4, 8 px).
  const GrayImage scene = dome_with_bumps(256, 256, /*with_block=*/false);
  BasReliefOptions linear;
  linear.mode = ReliefMode::linear;
  const double linear_energy = detail_energy(relief(scene, linear), 56, 2.0);
  for (const double sigma : {2.0, 4.0, 8.0}) {
    BasReliefOptions options;
    options.sigma_px = sigma;
    const double ratio = detail_energy(relief(scene, options), 56, 2.0) / linear_energy;
    std::printf("sigma %.0f px: detail ratio gradient/linear %.2f\n", sigma, ratio);
    RecordProperty("ratio_sigma_" + std::to_string(static_cast<int>(sigma)), std::to_string(ratio));
    EXPECT_GT(ratio, 1.0) << "sigma " << sigma;
  }
}

TEST(BasRelief, BadOptionsAreInvalidArgumentsNamingTheField) {
  struct Case {
    const char* field;
    double BasReliefOptions::*member;
  };
  const Case cases[] = {{"alpha_ratio", &BasReliefOptions::alpha_ratio},
                        {"beta", &BasReliefOptions::beta},
                        {"noise_threshold", &BasReliefOptions::noise_threshold},
                        {"sigma_px", &BasReliefOptions::sigma_px},
                        {"lambda", &BasReliefOptions::lambda},
                        {"gamma", &BasReliefOptions::gamma},
                        {"depth_mm", &BasReliefOptions::depth_mm},
                        {"silhouette_threshold", &BasReliefOptions::silhouette_threshold},
                        {"bilateral_sigma_space_px", &BasReliefOptions::bilateral_sigma_space_px},
                        {"bilateral_sigma_gray", &BasReliefOptions::bilateral_sigma_gray},
                        {"pitch_mm", &BasReliefOptions::pitch_mm},
                        {"tail_percent", &BasReliefOptions::tail_percent},
                        {"base_sigma_px", &BasReliefOptions::base_sigma_px},
                        {"picture_scale", &BasReliefOptions::picture_scale}};
  const GrayImage image(4, 4, 0.5f);
  for (const Case& c : cases) {
    for (const double bad : {std::nan(""), -1.0, std::numeric_limits<double>::infinity(),
                             c.field == std::string("lambda") ? -0.1 : 0.0}) {
      BasReliefOptions options;
      options.*c.member = bad;
      const auto checked = validate(options);
      ASSERT_FALSE(checked) << c.field << " = " << bad;
      EXPECT_EQ(checked.error().code, ErrorCode::invalid_argument);
      EXPECT_EQ(checked.error().field, c.field);
      EXPECT_NE(checked.error().message.find(c.field), std::string::npos);
      EXPECT_EQ(make_bas_relief(image, options).error().field, c.field);
    }
  }
  BasReliefOptions options;
  options.beta = 1.5;
  EXPECT_EQ(validate(options).error().field, "beta");
  options = {};
  options.threads = -2;
  EXPECT_EQ(validate(options).error().field, "threads");
  // Fields where 0 means "off": negative, NaN, infinite or over the top of the range are refused.
  const Case zero_ok[] = {{"presmooth_sigma_px", &BasReliefOptions::presmooth_sigma_px},
                          {"noise_floor_factor", &BasReliefOptions::noise_floor_factor},
                          {"tool_radius_mm", &BasReliefOptions::tool_radius_mm}};
  for (const Case& c : zero_ok) {
    for (const double bad : {std::nan(""), -0.5, std::numeric_limits<double>::infinity(), 1e6}) {
      options = {};
      options.*c.member = bad;
      ASSERT_FALSE(validate(options)) << c.field << " = " << bad;
      EXPECT_EQ(validate(options).error().field, c.field);
    }
    options = {};
    options.*c.member = 0.0;
    EXPECT_TRUE(validate(options)) << c.field;
  }
  for (const double bad : {std::nan(""), -0.1, 1.5}) {
    options = {};
    options.base_gain = bad;
    EXPECT_EQ(validate(options).error().field, "base_gain") << bad;
  }
  options = {};
  options.base_gain = 0.0;  // all of the base removed: allowed
  EXPECT_TRUE(validate(options));
  options.base_sigma_px = 1001.0;
  EXPECT_EQ(validate(options).error().field, "base_sigma_px");
  options = {};
  options.picture_scale = 1001.0;
  EXPECT_EQ(validate(options).error().field, "picture_scale");
  options = {};
  options.tail_percent = 25.0;
  EXPECT_EQ(validate(options).error().field, "tail_percent");
  options = {};
  options.scaling = static_cast<DepthScaling>(7);
  EXPECT_EQ(validate(options).error().field, "scaling");
  options = {};
  options.lambda = 0.0;  // no unsharp masking: allowed
  EXPECT_TRUE(validate(options));
  EXPECT_TRUE(validate(BasReliefOptions{}));
}

TEST(BasRelief, BadImagesAreInvalidArguments) {
  GrayImage wrong_size(4, 4, 0.5f);
  wrong_size.values.pop_back();
  EXPECT_EQ(make_bas_relief(wrong_size, {}).error().code, ErrorCode::invalid_argument);
  GrayImage wrong_mask(4, 4, 0.5f);
  wrong_mask.mask.assign(3, 1);
  EXPECT_EQ(make_bas_relief(wrong_mask, {}).error().field, "image");
  EXPECT_EQ(make_bas_relief(GrayImage{}, {}).error().code, ErrorCode::invalid_argument);
  GrayImage nan(4, 4, 0.5f);
  nan.values[5] = std::nanf("");
  EXPECT_EQ(make_bas_relief(nan, {}).error().code, ErrorCode::invalid_argument);
}

}  // namespace
}  // namespace basso
