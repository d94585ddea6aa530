// Shaded preview: Lambert's law properties — a flat field is uniform at sin(elevation), the plane
// facing the light is the brightest of all tilts, the default light comes from the upper left,
// background is the flat neutral grey, and the PNG has the field's size and orientation.
#include "basso/core/shaded_preview.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "basso/core/image_io.h"
#include "core/image_files.h"

namespace basso {
namespace {

// A plane z = gx * x + gy * y sampled on a rows x cols grid.
Heightfield plane(int rows, int cols, double gx, double gy, double pitch = 0.5) {
  Heightfield f(rows, cols, pitch);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) f.at(r, c) = static_cast<float>(gx * c * pitch + gy * r * pitch);
  return f;
}

TEST(ShadedPreview, FlatFieldIsUniformAtSineOfElevation) {
  auto image = shade_heightfield(Heightfield(6, 9, 0.1, -2.0f));
  ASSERT_TRUE(image);
  EXPECT_EQ(image->rows, 6);
  EXPECT_EQ(image->cols, 9);
  const auto expected =
      static_cast<std::uint8_t>(std::lround(255 * std::sin(std::numbers::pi / 4)));
  for (std::uint8_t v : image->pixels) EXPECT_EQ(v, expected);
}

TEST(ShadedPreview, PlaneFacingTheLightIsTheBrightest) {
  // Default light: azimuth 315° (upper left), elevation 45°: l = (-1/2, 1/2, 1/√2). The plane whose
  // normal is l has gradient (dz/dx, dz/dy) = (-lx/lz, -ly/lz) = (1/√2, -1/√2): rising to the right
  // and towards the bottom, i.e. facing up-left.
  const double g = 1 / std::sqrt(2.0);
  auto facing = shade_heightfield(plane(5, 5, g, -g));
  ASSERT_TRUE(facing);
  EXPECT_EQ(facing->at(2, 2), 255);
  for (double gx : {-1.0, -0.5, 0.0, 0.5, 1.0})
    for (double gy : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
      auto other = shade_heightfield(plane(5, 5, gx, gy));
      ASSERT_TRUE(other);
      EXPECT_LE(other->at(2, 2), facing->at(2, 2));
      const double n = std::sqrt(gx * gx + gy * gy + 1);
      const double lambert = std::max(0.0, (gx * 0.5 - gy * 0.5 + g) / n);
      EXPECT_NEAR(other->at(2, 2), 255 * lambert, 0.51) << gx << ", " << gy;
    }
}

TEST(ShadedPreview, LightComesFromTheUpperLeftOfThePicture) {
  // A ridge along the field's rows: the slope facing left (west) is lit, the one facing right dark.
  Heightfield f(9, 21, 0.5);
  for (int r = 0; r < 9; ++r)
    for (int c = 0; c < 21; ++c) f.at(r, c) = static_cast<float>(-std::abs(c - 10) * 0.5);
  auto image = shade_heightfield(f);
  ASSERT_TRUE(image);
  EXPECT_GT(image->at(4, 5), image->at(4, 15));
  // A slope rising towards the field's highest row (picture top) faces down: darker than flat.
  auto rising_up = shade_heightfield(plane(9, 9, 0.0, 1.0));
  auto flat = shade_heightfield(plane(9, 9, 0.0, 0.0));
  ASSERT_TRUE(rising_up && flat);
  EXPECT_LT(rising_up->at(4, 4), flat->at(4, 4));
}

TEST(ShadedPreview, OptionsChangeTheLight) {
  ShadeOptions overhead;
  overhead.elevation_deg = 90;
  auto flat = shade_heightfield(Heightfield(3, 3, 1.0), overhead);
  ASSERT_TRUE(flat);
  EXPECT_EQ(flat->at(1, 1), 255);
  ShadeOptions dim;
  dim.ambient = 0.5;
  auto back_lit = shade_heightfield(plane(5, 5, -10, 10), dim);  // faces away from the light
  ASSERT_TRUE(back_lit);
  EXPECT_EQ(back_lit->at(2, 2), 128);
}

TEST(ShadedPreview, BackgroundIsFlatNeutralGrey) {
  Heightfield f = plane(4, 4, 0.3, 0.1);
  f.mask.assign(f.size(), 1);
  f.mask[f.index(0, 0)] = 0;  // bottom-left sample: the picture's bottom-left pixel
  ShadeOptions options;
  options.background = 0.5;
  auto image = shade_heightfield(f, options);
  ASSERT_TRUE(image);
  EXPECT_EQ(image->at(3, 0), 128);
  EXPECT_NE(image->at(0, 0), 128);
}

TEST(ShadedPreview, PngHasTheFieldsSizeAndOrientation) {
  test::TempDir dir;
  Heightfield f(7, 11, 0.2);
  f.at(6, 10) = 1.0f;  // a spike at the picture's top-right corner
  auto written = write_shaded_preview(f, dir.file("p.png"));
  ASSERT_TRUE(written) << written.error().to_string();
  auto back = load_gray_image(dir.file("p.png"));
  ASSERT_TRUE(back) << back.error().to_string();
  ASSERT_EQ(back->rows, 7);
  ASSERT_EQ(back->cols, 11);
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 11; ++c)  // load flips rows back: GrayImage row r = field row r
      EXPECT_NEAR(back->at(r, c) * 255, written->at(6 - r, c), 1e-3);
  EXPECT_EQ(written->at(3, 3), written->at(4, 4));  // far from the spike: flat
}

TEST(ShadedPreviewErrors, BadInputsNameTheField) {
  auto field_of = [](const Heightfield& f, const ShadeOptions& o) {
    auto r = shade_heightfield(f, o);
    EXPECT_FALSE(r);
    return r ? std::string("ok") : r.error().field;
  };
  const Heightfield ok(3, 3, 0.1);
  EXPECT_EQ(field_of(Heightfield(), {}), "heightfield");
  EXPECT_EQ(field_of(Heightfield(3, 3, -1.0), {}), "pitch_mm");
  EXPECT_EQ(field_of(ok, {.elevation_deg = 0}), "elevation_deg");
  EXPECT_EQ(field_of(ok, {.elevation_deg = std::nan("")}), "elevation_deg");
  EXPECT_EQ(field_of(ok, {.azimuth_deg = std::nan("")}), "azimuth_deg");
  EXPECT_EQ(field_of(ok, {.ambient = 1.0}), "ambient");
  EXPECT_EQ(field_of(ok, {.z_scale = 0}), "z_scale");
  EXPECT_EQ(field_of(ok, {.background = 2}), "background");
  test::TempDir dir;
  auto io = write_shaded_preview(ok, dir.file("none/p.png"));
  ASSERT_FALSE(io);
  EXPECT_EQ(io.error().code, ErrorCode::io_error);
}

}  // namespace
}  // namespace basso
