// Heightmap PNG + sidecar: round trips (field → files → field within one 16-bit step, files →
// field → files byte-exact), orientation, masks, sidecar errors, and depth pictures.
#include "basso/core/heightmap_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/image_files.h"
#include "support/random_heightfield.h"

namespace basso {
namespace {

using test::RawPicture;
using test::TempDir;

Heightfield random_field(int rows, int cols, bool with_mask, unsigned seed) {
  return test::random_heightfield(rows, cols, seed,
                                  {.pitch_mm = 0.25,
                                   .origin_x_mm = 12.5,
                                   .origin_y_mm = -3.0,
                                   .depth_mm = 7.5f,
                                   .mask = with_mask});
}

TEST(HeightmapIo, SidecarPathReplacesTheExtension) {
  EXPECT_EQ(heightmap_sidecar_path("out/relief.png"), "out/relief.json");
  EXPECT_EQ(heightmap_sidecar_path("relief"), "relief.json");
}

TEST(HeightmapIo, FieldRoundTripsWithinOneSixteenBitStep) {
  TempDir dir;
  for (bool with_mask : {false, true}) {
    const Heightfield f = random_field(37, 53, with_mask, with_mask ? 7u : 8u);
    ASSERT_TRUE(save_heightmap(f, dir.file("h.png")));
    auto back = load_heightmap(dir.file("h.png"));
    ASSERT_TRUE(back) << back.error().to_string();
    EXPECT_EQ(back->rows, f.rows);
    EXPECT_EQ(back->cols, f.cols);
    EXPECT_EQ(back->pitch_mm, f.pitch_mm);
    EXPECT_EQ(back->origin_x_mm, f.origin_x_mm);
    EXPECT_EQ(back->origin_y_mm, f.origin_y_mm);
    EXPECT_EQ(back->mask, f.mask);
    const auto range = std::ranges::minmax(f.heights);
    const double step = (range.max - range.min) / 65535.0;
    for (std::size_t i = 0; i < f.size(); ++i)
      ASSERT_LE(std::abs(back->heights[i] - f.heights[i]), step * 0.5 + 1e-6) << i;
  }
}

TEST(HeightmapIo, FilesRoundTripByteExact) {
  TempDir dir;
  for (bool with_mask : {false, true}) {
    ASSERT_TRUE(save_heightmap(random_field(41, 29, with_mask, 3u), dir.file("a.png")));
    auto loaded = load_heightmap(dir.file("a.png"));
    ASSERT_TRUE(loaded) << loaded.error().to_string();
    ASSERT_TRUE(save_heightmap(*loaded, dir.file("b.png")));
    EXPECT_EQ(test::read_file(dir.file("a.png")), test::read_file(dir.file("b.png")));
    EXPECT_EQ(test::read_file(dir.file("a.json")), test::read_file(dir.file("b.json")));
    auto again = load_heightmap(dir.file("b.png"));
    ASSERT_TRUE(again);
    EXPECT_EQ(*again, *loaded);
  }
}

TEST(HeightmapIo, PngTopRowIsTheFieldsHighestRow) {
  TempDir dir;
  Heightfield f(2, 3, 1.0, -1.0f);
  f.at(1, 2) = 0.0f;  // highest row, last column: the picture's top-right pixel
  ASSERT_TRUE(save_heightmap(f, dir.file("o.png")));
  auto picture = load_gray_image(dir.file("o.png"));  // loaders flip back to field orientation
  ASSERT_TRUE(picture);
  EXPECT_FLOAT_EQ(picture->at(1, 2), 1.0f);
  EXPECT_FLOAT_EQ(picture->at(0, 0), 0.0f);
  const std::string png = test::read_file(dir.file("o.png"));
  EXPECT_EQ(static_cast<unsigned char>(png[24]), 16);  // IHDR bit depth
  EXPECT_EQ(static_cast<unsigned char>(png[25]), 0);   // gray without mask
}

TEST(HeightmapIo, FlatFieldRoundTripsExactly) {
  TempDir dir;
  const Heightfield f(4, 6, 0.5, -2.25f);
  ASSERT_TRUE(save_heightmap(f, dir.file("flat.png")));
  auto back = load_heightmap(dir.file("flat.png"));
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, f);
}

TEST(HeightmapIo, SaveRefusesBadFields) {
  TempDir dir;
  Heightfield f(3, 3, 0.1);
  f.at(1, 1) = std::nanf("");
  auto r = save_heightmap(f, dir.file("n.png"));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::invalid_argument);
  EXPECT_NE(r.error().message.find("row 1, column 1"), std::string::npos);
  EXPECT_FALSE(save_heightmap(Heightfield(), dir.file("e.png")));
  auto io = save_heightmap(Heightfield(2, 2, 0.1), dir.file("missing-dir/x.png"));
  ASSERT_FALSE(io);
  EXPECT_EQ(io.error().code, ErrorCode::io_error);
  EXPECT_EQ(io.error().file, dir.file("missing-dir/x.png"));
}

TEST(HeightmapIoErrors, SidecarProblemsNameTheSidecar) {
  TempDir dir;
  ASSERT_TRUE(save_heightmap(random_field(5, 4, false, 1u), dir.file("s.png")));
  const std::string json = dir.file("s.json");
  const std::string good = test::read_file(json);

  std::filesystem::remove(json);
  auto missing = load_heightmap(dir.file("s.png"));
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::file_not_found);
  EXPECT_EQ(missing.error().file, json);

  test::write_file(json, "{\n  \"format\": \"basso-heightmap\",\n  oops\n}");
  auto parse = load_heightmap(dir.file("s.png"));
  ASSERT_FALSE(parse);
  EXPECT_EQ(parse.error().code, ErrorCode::parse_error);
  EXPECT_EQ(parse.error().line, 3);

  std::string no_pitch = good;
  no_pitch.replace(no_pitch.find("\"pitch_mm\""), 10, "\"pitch_xx\"");
  test::write_file(json, no_pitch);
  auto field = load_heightmap(dir.file("s.png"));
  ASSERT_FALSE(field);
  EXPECT_EQ(field.error().code, ErrorCode::invalid_spec);
  EXPECT_EQ(field.error().field, "pitch_mm");

  std::string wrong_rows = good;
  wrong_rows.replace(wrong_rows.find("\"rows\": 5"), 9, "\"rows\": 6");
  test::write_file(json, wrong_rows);
  auto size = load_heightmap(dir.file("s.png"));
  ASSERT_FALSE(size);
  EXPECT_EQ(size.error().code, ErrorCode::bad_format);
  EXPECT_NE(size.error().message.find("4 x 5"), std::string::npos) << size.error().message;
}

TEST(DepthImage, WhiteIsStockTopBlackIsFullDepth) {
  TempDir dir;
  RawPicture p(3, 1, 1, 8);
  p.at(0, 0) = 255, p.at(0, 1) = 0, p.at(0, 2) = 51;
  test::write_file(dir.file("d.png"), test::encode_png(p));
  DepthImageOptions options;
  options.depth_mm = 4.0;
  options.pitch_mm = 0.5;
  auto f = load_depth_image(dir.file("d.png"), options);
  ASSERT_TRUE(f) << f.error().to_string();
  EXPECT_EQ(f->pitch_mm, 0.5);
  EXPECT_FLOAT_EQ(f->at(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(f->at(0, 1), -4.0f);
  EXPECT_NEAR(f->at(0, 2), -3.2, 1e-5);
  options.invert = true;
  auto inverted = load_depth_image(dir.file("d.png"), options);
  ASSERT_TRUE(inverted);
  EXPECT_FLOAT_EQ(inverted->at(0, 0), -4.0f);
  EXPECT_FLOAT_EQ(inverted->at(0, 1), 0.0f);
}

TEST(DepthImage, SixteenBitAndAlphaBackground) {
  TempDir dir;
  RawPicture p(2, 1, 2, 16);
  p.at(0, 0, 0) = 65535, p.at(0, 0, 1) = 0;      // white but transparent
  p.at(0, 1, 0) = 32768, p.at(0, 1, 1) = 65535;  // mid gray, opaque
  test::write_file(dir.file("d16.png"), test::encode_png(p));
  auto f = load_depth_image(dir.file("d16.png"), {.depth_mm = 2.0});
  ASSERT_TRUE(f) << f.error().to_string();
  EXPECT_EQ(f->mask, (std::vector<std::uint8_t>{0, 1}));
  EXPECT_FLOAT_EQ(f->at(0, 0), -2.0f);  // background at the base level
  EXPECT_NEAR(f->at(0, 1), (32768 / 65535.0 - 1) * 2.0, 1e-6);
}

TEST(DepthImage, OptionsAndFilesAreValidated) {
  TempDir dir;
  test::write_file(dir.file("d.png"), test::encode_png(RawPicture(2, 2, 1, 8)));
  for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    auto r = load_depth_image(dir.file("d.png"), {.depth_mm = bad});
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().field, "depth_mm");
    auto p = load_depth_image(dir.file("d.png"), {.pitch_mm = bad});
    ASSERT_FALSE(p);
    EXPECT_EQ(p.error().field, "pitch_mm");
  }
  auto missing = load_depth_image(dir.file("none.png"));
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::file_not_found);
}

}  // namespace
}  // namespace basso
