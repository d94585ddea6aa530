// JPEG deblocking (basso/core/deblock.h): block steps on flat blocks become ramps, picture edges
// and texture are left alone, and a real quality-30 JPEG decodes closer to what was encoded.

#include "basso/core/deblock.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "basso/core/image_io.h"

namespace basso {
namespace {

// A w × h gray picture, one channel, from f(x, y).
template <class F>
std::vector<float> picture(int w, int h, F f) {
  std::vector<float> v(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) v[static_cast<std::size_t>(y) * w + x] = f(x, y);
  return v;
}

// Mean |step| across block boundaries (x = 8k) and inside blocks (other x), along rows.
struct Steps {
  double boundary = 0, inside = 0;
};
Steps row_steps(const std::vector<float>& v, int w, int h) {
  double b = 0, i = 0;
  long nb = 0, ni = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 1; x < w; ++x) {
      const double s = std::fabs(v[static_cast<std::size_t>(y) * w + x] -
                                 v[static_cast<std::size_t>(y) * w + x - 1]);
      if (x % 8 == 0)
        b += s, ++nb;
      else
        i += s, ++ni;
    }
  return {b / nb, i / ni};
}

double rms_difference(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0;
  for (std::size_t k = 0; k < a.size(); ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

TEST(Deblock, BlockMeansOfARampBecomeARampAgain) {
  // The ramp 1.2 x + 0.6 y (gray levels), each 8 × 8 block replaced by its mean: the picture JPEG
  // leaves when it keeps only the DC coefficients.
  const int w = 64, h = 48;
  const auto ramp = [](int x, int y) { return 60.0f + 1.2f * x + 0.6f * y; };
  const std::vector<float> truth = picture(w, h, ramp);
  std::vector<float> blocky = picture(
      w, h, [&](int x, int y) { return ramp(x / 8 * 8, y / 8 * 8) + 1.2f * 3.5f + 0.6f * 3.5f; });
  const double before = rms_difference(blocky, truth);
  const Steps steps_before = row_steps(blocky, w, h);
  deblock_8x8(blocky, w, h, 1, jpeg_deblock_limits(40));  // 5 gray levels per DC step
  const Steps steps_after = row_steps(blocky, w, h);
  EXPECT_NEAR(steps_before.boundary, 9.6, 1e-4);  // 8 × 1.2
  EXPECT_LT(steps_after.boundary, 0.2 * steps_before.boundary);
  EXPECT_LT(rms_difference(blocky, truth), 0.5 * before);
}

TEST(Deblock, PictureEdgesAndTextureAreLeftAlone) {
  const int w = 32, h = 32;
  const DeblockOptions limits = jpeg_deblock_limits(40);  // step limit 15, flat limit 5
  // A dark/bright edge of 60 gray levels on the boundary x = 16: a picture edge, not coding.
  std::vector<float> edge = picture(w, h, [](int x, int) { return x < 16 ? 50.0f : 110.0f; });
  const std::vector<float> edge_before = edge;
  deblock_8x8(edge, w, h, 1, limits);
  EXPECT_EQ(edge, edge_before);
  // Texture (a checkerboard of ±8 gray levels) with a small block step: not flat, left alone.
  std::vector<float> texture = picture(w, h, [](int x, int y) {
    return 100.0f + ((x + y) % 2 == 0 ? 8.0f : -8.0f) + (x >= 8 ? 4.0f : 0.0f);
  });
  const std::vector<float> texture_before = texture;
  deblock_8x8(texture, w, h, 1, limits);
  EXPECT_EQ(texture, texture_before);
  // No limit, nothing changes; a boundary without 4 samples on its far side neither.
  std::vector<float> small = picture(11, 11, [](int x, int) { return x < 8 ? 0.0f : 3.0f; });
  const std::vector<float> small_before = small;
  deblock_8x8(small, 11, 11, 1, limits);
  EXPECT_EQ(small, small_before);
  deblock_8x8(edge, w, h, 1, DeblockOptions{});
  EXPECT_EQ(edge, edge_before);
}

TEST(Deblock, ChannelsAreFilteredEachOnItsOwn) {
  // Two channels: the first blocky, the second a picture edge; only the first changes.
  const int w = 16, h = 8;
  std::vector<float> v(static_cast<std::size_t>(w) * h * 2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      v[(static_cast<std::size_t>(y) * w + x) * 2] = x < 8 ? 100.0f : 106.0f;
      v[(static_cast<std::size_t>(y) * w + x) * 2 + 1] = x < 8 ? 0.0f : 200.0f;
    }
  deblock_8x8(v, w, h, 2, jpeg_deblock_limits(40));
  const std::size_t p0 = 7 * 2, q0 = 8 * 2;     // row 0, columns 7 and 8
  EXPECT_NEAR(v[q0] - v[p0], 6.0 / 8.0, 1e-4);  // step d spread as a ramp: d/8 remains
  EXPECT_EQ(v[p0 + 1], 0.0f);
  EXPECT_EQ(v[q0 + 1], 200.0f);
}

TEST(Deblock, RealQuality10JpegDecodesCloserToTheEncodedRamp) {
  // ramp_q10.jpg (tests/core/data/make_jpeg_fixture.cpp): the ramp 60 + 0.6 x + 0.3 y at
  // quality 10. Rows are flipped by the decoder: row r of the image is the file's row 63 − r.
  const std::string path = BASSO_SOURCE_DIR "/tests/core/data/ramp_q10.jpg";
  ImageLoadOptions raw_options;
  raw_options.jpeg_deblock = false;
  auto raw = load_gray_image(path, raw_options);
  auto smoothed = load_gray_image(path);
  ASSERT_TRUE(raw) << raw.error().to_string();
  ASSERT_TRUE(smoothed) << smoothed.error().to_string();
  const std::vector<float> truth =
      picture(64, 64, [](int x, int r) { return (60.0f + 0.6f * x + 0.3f * (63 - r)) / 255.0f; });
  const Steps raw_steps = row_steps(raw->values, 64, 64);
  const Steps smooth_steps = row_steps(smoothed->values, 64, 64);
  // The raw decode shows its blocks: steps at the boundaries well above those inside.
  EXPECT_GT(raw_steps.boundary, 1.5 * raw_steps.inside);
  EXPECT_LT(smooth_steps.boundary, 0.7 * raw_steps.boundary);
  EXPECT_LT(rms_difference(smoothed->values, truth), rms_difference(raw->values, truth));
}

}  // namespace
}  // namespace basso
