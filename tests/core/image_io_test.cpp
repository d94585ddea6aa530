// Picture loading: formats, bit depths, luminance weights, alpha → mask, orientation, and every
// kind of bad file (missing, directory, empty, text, truncated, corrupt, over the pixel limit).
#include "basso/core/image_io.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/image_files.h"

namespace basso {
namespace {

using test::RawPicture;
using test::TempDir;

const std::string kJpegFixture = BASSO_SOURCE_DIR "/tests/core/data/gradient_east.jpg";

// A 5 x 3 gray picture whose sample at (row from top t, column c) is a distinct value.
RawPicture numbered_gray(int bits) {
  RawPicture p(5, 3, 1, bits);
  const int scale = bits == 16 ? 4000 : 15;
  for (int t = 0; t < 3; ++t)
    for (int c = 0; c < 5; ++c) p.at(t, c) = static_cast<std::uint16_t>((t * 5 + c + 1) * scale);
  return p;
}

Result<GrayImage> load_bytes(const TempDir& dir, const std::string& name, const std::string& bytes,
                             const ImageLoadOptions& options = {}) {
  test::write_file(dir.file(name), bytes);
  return load_gray_image(dir.file(name), options);
}

void expect_error(const Result<GrayImage>& r, ErrorCode code, const std::string& file,
                  const std::string& words) {
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, code) << r.error().to_string();
  EXPECT_EQ(r.error().file, file);
  EXPECT_NE(r.error().to_string().find(file), std::string::npos);
  EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().message;
}

TEST(ImageIo, Png8BitGrayIsScaledAndFlippedBottomRowFirst) {
  TempDir dir;
  auto image = load_bytes(dir, "g8.png", test::encode_png(numbered_gray(8)));
  ASSERT_TRUE(image) << image.error().to_string();
  ASSERT_EQ(image->rows, 3);
  ASSERT_EQ(image->cols, 5);
  EXPECT_TRUE(image->mask.empty());
  for (int t = 0; t < 3; ++t)
    for (int c = 0; c < 5; ++c)
      EXPECT_FLOAT_EQ(image->at(2 - t, c), (t * 5 + c + 1) * 15 / 255.0f) << t << "," << c;
}

TEST(ImageIo, Png16BitGrayKeepsEverySixteenBitLevel) {
  TempDir dir;
  auto image = load_bytes(dir, "g16.png", test::encode_png(numbered_gray(16)));
  ASSERT_TRUE(image) << image.error().to_string();
  for (int t = 0; t < 3; ++t)
    for (int c = 0; c < 5; ++c)
      EXPECT_NEAR(image->at(2 - t, c), (t * 5 + c + 1) * 4000 / 65535.0, 1e-7);
}

TEST(ImageIo, ColourBecomesRec709LuminanceInRgbOrder) {
  TempDir dir;
  RawPicture p(3, 1, 3, 8);
  p.at(0, 0, 0) = 255;  // red
  p.at(0, 1, 1) = 255;  // green
  p.at(0, 2, 2) = 255;  // blue
  for (const auto& [name, bytes] : {std::pair{"rgb.png", test::encode_png(p)},
                                    {"rgb.bmp", test::encode_bmp(p)},
                                    {"rgb.tif", test::encode_tiff(p)}}) {
    auto image = load_bytes(dir, name, bytes);
    ASSERT_TRUE(image) << image.error().to_string();
    EXPECT_NEAR(image->at(0, 0), 0.2126, 1e-6) << name;
    EXPECT_NEAR(image->at(0, 1), 0.7152, 1e-6) << name;
    EXPECT_NEAR(image->at(0, 2), 0.0722, 1e-6) << name;
  }
}

TEST(ImageIo, Rgb16BitPngAndTiffUseSixteenBitScale) {
  TempDir dir;
  RawPicture p(2, 1, 3, 16);
  for (int ch = 0; ch < 3; ++ch) p.at(0, 0, ch) = 65535, p.at(0, 1, ch) = 32768;
  for (const auto& [name, bytes] :
       {std::pair{"rgb16.png", test::encode_png(p)}, {"rgb16.tif", test::encode_tiff(p)}}) {
    auto image = load_bytes(dir, name, bytes);
    ASSERT_TRUE(image) << image.error().to_string();
    EXPECT_NEAR(image->at(0, 0), 1.0, 1e-6) << name;
    EXPECT_NEAR(image->at(0, 1), 32768 / 65535.0, 1e-6) << name;
  }
}

TEST(ImageIo, Gray16BitTiffIsRead) {
  TempDir dir;
  auto image = load_bytes(dir, "g16.tif", test::encode_tiff(numbered_gray(16)));
  ASSERT_TRUE(image) << image.error().to_string();
  EXPECT_NEAR(image->at(2, 0), 4000 / 65535.0, 1e-7);  // top-left of the file
  EXPECT_NEAR(image->at(0, 4), 15 * 4000 / 65535.0, 1e-7);
}

TEST(ImageIo, AlphaBelowHalfIsBackground) {
  TempDir dir;
  RawPicture rgba(4, 1, 4, 16);
  const std::uint16_t alpha[] = {0, 32767, 32768, 65535};
  for (int c = 0; c < 4; ++c) rgba.at(0, c, 3) = alpha[c];
  auto image = load_bytes(dir, "rgba16.png", test::encode_png(rgba));
  ASSERT_TRUE(image) << image.error().to_string();
  EXPECT_EQ(image->mask, (std::vector<std::uint8_t>{0, 0, 1, 1}));

  RawPicture ga(3, 1, 2, 8);
  const std::uint16_t alpha8[] = {127, 128, 255};
  for (int c = 0; c < 3; ++c) ga.at(0, c, 0) = 200, ga.at(0, c, 1) = alpha8[c];
  auto gray_alpha = load_bytes(dir, "ga8.png", test::encode_png(ga));
  ASSERT_TRUE(gray_alpha) << gray_alpha.error().to_string();
  EXPECT_EQ(gray_alpha->mask, (std::vector<std::uint8_t>{0, 1, 1}));
  EXPECT_NEAR(gray_alpha->at(0, 0), 200 / 255.0, 1e-6);
}

TEST(ImageIo, MaskIsFlippedWithThePixels) {
  TempDir dir;
  RawPicture p(1, 2, 2, 8);
  p.at(0, 0, 1) = 255;  // top opaque, bottom transparent
  auto image = load_bytes(dir, "tall.png", test::encode_png(p));
  ASSERT_TRUE(image) << image.error().to_string();
  EXPECT_EQ(image->mask, (std::vector<std::uint8_t>{0, 1}));
}

TEST(ImageIo, FullyTransparentPictureIsRefused) {
  TempDir dir;
  expect_error(load_bytes(dir, "clear.png", test::encode_png(RawPicture(4, 4, 4, 8))),
               ErrorCode::bad_format, dir.file("clear.png"), "transparent");
}

TEST(ImageIo, JpegFixtureDecodesToItsGradientAndRedLuminance) {
  auto image = load_gray_image(kJpegFixture);
  ASSERT_TRUE(image) << image.error().to_string();
  ASSERT_EQ(image->rows, 32);
  ASSERT_EQ(image->cols, 64);
  for (int c = 4; c < 60; c += 5) {
    EXPECT_NEAR(image->at(26, c), 4 * c / 255.0, 0.03) << c;  // top half of the picture
    EXPECT_NEAR(image->at(6, c), 0.2126, 0.03) << c;          // red bottom half
  }
}

TEST(ImageIo, HeaderGivesFormatAndSizeWithoutDecoding) {
  const std::string png = test::encode_png(numbered_gray(8));
  auto header = read_image_header(std::as_bytes(std::span(png)), "x.png");
  ASSERT_TRUE(header);
  EXPECT_EQ(header->format, ImageFormat::png);
  EXPECT_EQ(header->width, 5);
  EXPECT_EQ(header->height, 3);
  const std::string jpeg = test::read_file(kJpegFixture);
  auto jpeg_header = read_image_header(std::as_bytes(std::span(jpeg)), "x.jpg");
  ASSERT_TRUE(jpeg_header) << jpeg_header.error().to_string();
  EXPECT_EQ(jpeg_header->format, ImageFormat::jpeg);
  EXPECT_EQ(jpeg_header->width, 64);
  EXPECT_EQ(jpeg_header->height, 32);
}

TEST(ImageIo, DecodesFromMemoryNamingTheGivenName) {
  const std::string png = test::encode_png(numbered_gray(8));
  auto image = decode_gray_image(std::as_bytes(std::span(png)), "upload.png");
  ASSERT_TRUE(image);
  EXPECT_EQ(image->cols, 5);
  const std::string text = "hello";
  auto bad = decode_gray_image(std::as_bytes(std::span(text)), "upload.png");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().file, "upload.png");
}

TEST(ImageIoErrors, MissingFile) {
  TempDir dir;
  expect_error(load_gray_image(dir.file("nope.png")), ErrorCode::file_not_found,
               dir.file("nope.png"), "no such file");
}

TEST(ImageIoErrors, DirectoryIsUnreadable) {
  TempDir dir;
  expect_error(load_gray_image(dir.path().string()), ErrorCode::file_unreadable,
               dir.path().string(), "directory");
}

TEST(ImageIoErrors, EmptyFile) {
  TempDir dir;
  expect_error(load_bytes(dir, "empty.png", ""), ErrorCode::bad_format, dir.file("empty.png"),
               "empty");
}

TEST(ImageIoErrors, TextNamedPng) {
  TempDir dir;
  expect_error(load_bytes(dir, "notes.png", "this is not a picture\n"), ErrorCode::bad_format,
               dir.file("notes.png"),
               "not a PNG, JPEG, TIFF or BMP image (the file starts with \"this is ");
}

TEST(ImageIoErrors, TruncatedPngAtEveryLength) {
  TempDir dir;
  const std::string png = test::encode_png(numbered_gray(16));
  for (std::size_t n = 1; n < png.size(); n += 3) {
    auto r = load_bytes(dir, "cut.png", png.substr(0, n));
    ASSERT_FALSE(r) << n;
    EXPECT_EQ(r.error().code, ErrorCode::bad_format) << n;
    EXPECT_EQ(r.error().file, dir.file("cut.png"));
  }
  expect_error(load_bytes(dir, "cut.png", png.substr(0, png.size() / 2)), ErrorCode::bad_format,
               dir.file("cut.png"), "truncated PNG");
}

TEST(ImageIoErrors, CorruptPngDataIsReportedNotDecoded) {
  TempDir dir;
  std::string png = test::encode_png(numbered_gray(8));
  png[png.size() - 20] ^= 0x5A;  // inside IDAT: the CRC no longer matches
  expect_error(load_bytes(dir, "bad.png", png), ErrorCode::bad_format, dir.file("bad.png"),
               "corrupt PNG");
}

TEST(ImageIoErrors, TruncatedJpegBmpTiff) {
  TempDir dir;
  const std::string jpeg = test::read_file(kJpegFixture);
  expect_error(load_bytes(dir, "cut.jpg", jpeg.substr(0, jpeg.size() * 2 / 3)),
               ErrorCode::bad_format, dir.file("cut.jpg"), "truncated JPEG");
  RawPicture rgb(8, 8, 3, 8);
  const std::string bmp = test::encode_bmp(rgb);
  expect_error(load_bytes(dir, "cut.bmp", bmp.substr(0, bmp.size() - 10)), ErrorCode::bad_format,
               dir.file("cut.bmp"), "truncated BMP");
  const std::string tiff = test::encode_tiff(rgb);
  auto r = load_bytes(dir, "cut.tif", tiff.substr(0, tiff.size() - 50));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::bad_format) << r.error().to_string();
}

TEST(ImageIoErrors, OverThePixelLimit) {
  TempDir dir;
  RawPicture p(200, 100, 1, 8);  // 0.02 megapixels
  ImageLoadOptions options;
  options.max_megapixels = 0.01;
  expect_error(load_bytes(dir, "big.png", test::encode_png(p), options), ErrorCode::too_large,
               dir.file("big.png"), "over the limit of 0.01 megapixels");
  options.max_megapixels = 0.02;
  EXPECT_TRUE(load_gray_image(dir.file("big.png"), options));
}

TEST(ImageIoErrors, DecompressionBombIsRefusedFromItsHeader) {
  TempDir dir;
  // A valid PNG header claiming 100000 x 100000 pixels (10 gigapixels) with one tiny IDAT.
  RawPicture tiny(1, 1, 1, 8);
  std::string png = test::encode_png(tiny);
  std::string ihdr;
  test::put_be32(ihdr, 100000);
  test::put_be32(ihdr, 100000);
  ihdr += std::string("\x08\x00\x00\x00\x00", 5);
  png.replace(16, 13, ihdr);
  png.replace(29, 4, "");
  std::string crc;
  test::put_be32(crc, test::crc32("IHDR" + ihdr));
  png.insert(29, crc);
  expect_error(load_bytes(dir, "bomb.png", png), ErrorCode::too_large, dir.file("bomb.png"),
               "100000 x 100000 pixels");
}

TEST(ImageIoErrors, BadOptionsNameTheField) {
  TempDir dir;
  test::write_file(dir.file("ok.png"), test::encode_png(numbered_gray(8)));
  for (double bad : {0.0, -1.0, std::nan("")}) {
    ImageLoadOptions options;
    options.max_megapixels = bad;
    auto r = load_gray_image(dir.file("ok.png"), options);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::invalid_argument);
    EXPECT_EQ(r.error().field, "max_megapixels");
  }
}

TEST(ImageIoErrors, FileOverTheByteLimit) {
  TempDir dir;
  RawPicture p(100, 100, 1, 8);
  ImageLoadOptions options;
  options.max_file_mib = 1.0 / 1024;  // 1 KiB
  expect_error(load_bytes(dir, "large.png", test::encode_png(p), options), ErrorCode::too_large,
               dir.file("large.png"), "bytes is over the limit");
}

}  // namespace
}  // namespace basso
