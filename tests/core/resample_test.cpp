// Picture → sample grid: the grid arithmetic (exact width, pitch within half a sample, aspect
// kept), area resampling (block means when shrinking by whole factors), cubic enlargement (exact
// on ramps, no periodic component at the source pitch in the relief), masks staying 0/1.
#include "basso/core/resample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "basso/core/bas_relief.h"
#include "basso/core/relief_from_picture.h"

namespace basso {
namespace {

TEST(Grid, WidthGivesExactWidthAndAspect) {
  auto g = grid_for_picture(400, 600, {.width_mm = 60.0, .pitch_mm = 0.1});
  ASSERT_TRUE(g) << g.error().to_string();
  EXPECT_EQ(g->cols, 601);
  EXPECT_EQ(g->rows, 401);
  EXPECT_NEAR(g->pitch_mm, 0.1, 1e-12);
  EXPECT_NEAR(g->width_mm(), 60.0, 1e-9);
  EXPECT_NEAR(g->height_mm(), 40.0, 1e-9);
}

TEST(Grid, HeightDrivesWhenNoWidth) {
  auto g = grid_for_picture(300, 100, {.height_mm = 45.0, .pitch_mm = 0.7});
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->height_mm(), 45.0, 1e-9);
  EXPECT_NEAR(g->pitch_mm, 0.7, 0.7 / 2 / 64);
  EXPECT_NEAR(g->width_mm(), 15.0, g->pitch_mm);
}

TEST(Grid, BadRequestsNameTheField) {
  auto field_of = [](const GridRequest& q) {
    auto g = grid_for_picture(10, 10, q);
    EXPECT_FALSE(g);
    return g ? std::string("ok") : g.error().field;
  };
  EXPECT_EQ(field_of({.width_mm = -1}), "width_mm");
  EXPECT_EQ(field_of({.width_mm = std::nan("")}), "width_mm");
  EXPECT_EQ(field_of({.width_mm = 0, .height_mm = 0}), "width_mm");
  EXPECT_EQ(field_of({.width_mm = 10, .pitch_mm = 0}), "pitch_mm");
  EXPECT_EQ(field_of({.width_mm = 10, .pitch_mm = std::nan("")}), "pitch_mm");
  auto huge = grid_for_picture(10, 10, {.width_mm = 1000, .pitch_mm = 0.001});
  ASSERT_FALSE(huge);
  EXPECT_EQ(huge.error().code, ErrorCode::too_large);
}

TEST(Resample, ShrinkingByWholeFactorsAveragesBlocks) {
  GrayImage image(4, 6);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 6; ++c) image.at(r, c) = static_cast<float>(r * 6 + c) / 24.0f;
  auto small = resample(image, 2, 3);
  ASSERT_TRUE(small);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) {
      const float mean = (image.at(2 * r, 2 * c) + image.at(2 * r, 2 * c + 1) +
                          image.at(2 * r + 1, 2 * c) + image.at(2 * r + 1, 2 * c + 1)) /
                         4;
      EXPECT_NEAR(small->at(r, c), mean, 1e-6);
    }
}

TEST(Resample, ConstantStaysConstantAndMaskStaysBinary) {
  GrayImage image(30, 20, 0.25f);
  image.mask.assign(image.size(), 0);
  for (int r = 10; r < 20; ++r)
    for (int c = 5; c < 15; ++c) image.mask[image.index(r, c)] = 1;
  for (auto [rows, cols] : {std::pair{7, 13}, {61, 41}, {30, 20}}) {
    auto out = resample(image, rows, cols);
    ASSERT_TRUE(out);
    ASSERT_EQ(out->rows, rows);
    ASSERT_EQ(out->cols, cols);
    for (float v : out->values) EXPECT_NEAR(v, 0.25f, 1e-6);
    ASSERT_EQ(out->mask.size(), out->size());
    int inside = 0;
    for (auto m : out->mask) {
      EXPECT_TRUE(m == 0 || m == 1);
      inside += m;
    }
    EXPECT_NEAR(inside / double(out->size()), 100.0 / 600.0, 0.08);
  }
  EXPECT_EQ(*resample(image, 30, 20), image);
}

TEST(Resample, BadSizesAreRefused) {
  EXPECT_FALSE(resample(GrayImage(3, 3), 0, 3));
  EXPECT_FALSE(resample(GrayImage(), 3, 3));
}

// Amplitude of the component of period `period` samples in row `r` of `h` after removing the
// best straight line (the ramp), over the central columns.
double periodic_amplitude(const Heightfield& h, int r, double period) {
  const int c0 = h.cols / 5, c1 = h.cols - h.cols / 5, n = c1 - c0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int c = c0; c < c1; ++c)
    sx += c, sy += h.at(r, c), sxx += double(c) * c, sxy += c * double(h.at(r, c));
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), icpt = (sy - slope * sx) / n;
  std::complex<double> sum = 0;
  for (int c = c0; c < c1; ++c)
    sum += (h.at(r, c) - (icpt + slope * c)) * std::polar(1.0, -2 * std::numbers::pi * c / period);
  return 2 * std::abs(sum) / n;
}

TEST(Resample, EnlargingIsExactOnARamp) {
  GrayImage ramp(9, 20);
  for (int r = 0; r < 9; ++r)
    for (int c = 0; c < 20; ++c) ramp.at(r, c) = 0.1f + 0.04f * c;
  auto big = resample(ramp, 15, 34);  // 1.7x across
  ASSERT_TRUE(big);
  // Pixel centres aligned: output column j sits at source x = (j + 0.5)/1.7 − 0.5.
  for (int j = 4; j < 30; ++j)
    EXPECT_NEAR(big->at(7, j), 0.1 + 0.04 * ((j + 0.5) * 20 / 34 - 0.5), 1e-5) << j;
}

TEST(Resample, SmoothRampEnlargedHasNoPeriodicComponentAtTheSourcePitch) {
  // Issue 12: a picture enlarged 1.7x with unevenly spaced samples gives the gradient relief a
  // cross-hatch at the source pixel pitch (1.7 output samples). The cubic enlargement must not:
  // the relief of an enlarged smooth ramp has no component at that period, while the same ramp
  // enlarged by repeating pixels (the uneven spacing, exaggerated) has a clear one.
  const int rows = 60, cols = 60, out = 102;
  GrayImage ramp(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) ramp.at(r, c) = 0.2f + 0.6f * (c + 0.3f * r) / cols;
  auto cubic = resample(ramp, out, out);
  ASSERT_TRUE(cubic);
  GrayImage repeated(out, out);
  for (int i = 0; i < out; ++i)
    for (int j = 0; j < out; ++j) repeated.at(i, j) = ramp.at(i * rows / out, j * cols / out);
  BasReliefOptions o;
  o.depth_mm = 3.0;
  o.presmooth_sigma_px = 0.0;  // the enlargement alone (pre-smoothing would also hide the rhythm)
  auto smooth = make_bas_relief(*cubic, o), stepped = make_bas_relief(repeated, o);
  ASSERT_TRUE(smooth && stepped);
  const double period = double(out) / cols;  // 1.7 samples
  const double a_smooth = periodic_amplitude(*smooth, out / 2, period);
  const double a_stepped = periodic_amplitude(*stepped, out / 2, period);
  RecordProperty("amplitude_cubic_mm", std::to_string(a_smooth));
  RecordProperty("amplitude_repeated_mm", std::to_string(a_stepped));
  EXPECT_LT(a_smooth, 1e-3 * o.depth_mm);
  EXPECT_GT(a_stepped, 10 * a_smooth);
}

TEST(Resample, ReliefFromPictureSmoothsInPicturePixels) {
  // relief_from_picture tells make_bas_relief how much it enlarged the picture (picture_scale =
  // samples per picture pixel), so that the pre-smoothing's σ is in picture pixels: its relief is
  // make_bas_relief of the resampled picture with that scale, exactly.
  const int rows = 40, cols = 50;
  GrayImage picture(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      picture.at(r, c) = 0.5f + 0.3f * std::sin(0.4f * c) * std::cos(0.3f * r) +
                         ((r / 5 + c / 5) % 2 == 0 ? 0.1f : 0.0f);
  GridRequest request;
  request.width_mm = 12.4;  // 125 samples across: 2.5× the picture
  request.pitch_mm = 0.1;
  BasReliefOptions o;
  o.depth_mm = 2.0;
  auto made = relief_from_picture(picture, request, o);
  ASSERT_TRUE(made) << made.error().to_string();
  const SampleGrid grid = *grid_for_picture(rows, cols, request);
  ASSERT_EQ(grid.cols, 125);
  o.pitch_mm = grid.pitch_mm;
  o.picture_scale = std::sqrt(double(grid.rows) * grid.cols / (rows * cols));
  EXPECT_NEAR(o.picture_scale, 2.5, 0.02);
  auto expected = make_bas_relief(*resample(picture, grid.rows, grid.cols), o);
  ASSERT_TRUE(expected);
  EXPECT_EQ(made->heights, expected->heights);
  o.picture_scale = 1.0;  // σ in samples instead: a different relief
  EXPECT_NE(make_bas_relief(*resample(picture, grid.rows, grid.cols), o)->heights, made->heights);
}

}  // namespace
}  // namespace basso
