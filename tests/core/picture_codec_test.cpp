// The picture codecs behind load_gray_image and write_png (libpng, libjpeg-turbo, libtiff, the
// BMP reader): EXIF orientation, TIFF sizes read the way libtiff reads them (issue 18), palette
// and top-down BMPs, and write_png round trips at 8 and 16 bits with real deflate compression.
#include <gtest/gtest.h>

#include <cmath>

#include "basso/base/parallel.h"
#include "basso/core/image_io.h"
#include "basso/core/png_file.h"
#include "core/image_files.h"

namespace basso {
namespace {

using test::RawPicture;
using test::TempDir;

const std::string kJpegFixture = BASSO_SOURCE_DIR "/tests/core/data/gradient_east.jpg";

Result<GrayImage> decode(const std::string& bytes, const ImageLoadOptions& options = {}) {
  return decode_gray_image(std::as_bytes(std::span(bytes)), "picture", options);
}

// gradient_east.jpg with an APP1 "Exif" segment right after SOI carrying Orientation = `o`.
std::string jpeg_with_orientation(int o, bool big_endian) {
  const std::string jpeg = test::read_file(kJpegFixture);
  std::string tiff =
      big_endian ? std::string("MM\0*\0\0\0\x08", 8) : std::string("II*\0\x08\0\0\0", 8);
  auto u16 = [&](std::uint32_t v) {
    if (big_endian)
      tiff += static_cast<char>(v >> 8), tiff += static_cast<char>(v & 0xFF);
    else
      tiff += static_cast<char>(v & 0xFF), tiff += static_cast<char>(v >> 8);
  };
  u16(1);                                      // one entry
  u16(0x0112), u16(3);                         // Orientation, SHORT
  u16(1), u16(0);                              // count 1
  u16(static_cast<std::uint32_t>(o)), u16(0);  // value, padding
  u16(0), u16(0);                              // no next IFD
  const std::string body = std::string("Exif\0\0", 6) + tiff;
  std::string app1 = "\xFF\xE1";
  app1 += static_cast<char>((body.size() + 2) >> 8);
  app1 += static_cast<char>((body.size() + 2) & 0xFF);
  return jpeg.substr(0, 2) + app1 + body + jpeg.substr(2);
}

TEST(PictureCodecs, JpegExifOrientationSixIsTurnedClockwise) {
  // Stored 64 x 32: gray ramp 4·column on top, red below. Orientation 6 = "rotate 90° clockwise
  // to view": 32 wide, 64 tall, the ramp on the right half brightening downwards, red on the left.
  for (const bool big_endian : {false, true}) {
    auto image = decode(jpeg_with_orientation(6, big_endian));
    ASSERT_TRUE(image) << image.error().to_string();
    ASSERT_EQ(image->cols, 32);
    ASSERT_EQ(image->rows, 64);
    for (int y = 4; y < 60; y += 5) {  // y from the top; GrayImage row 0 is the bottom
      EXPECT_NEAR(image->at(63 - y, 26), 4 * y / 255.0, 0.03) << y;
      EXPECT_NEAR(image->at(63 - y, 6), 0.2126, 0.03) << y;
    }
  }
}

TEST(PictureCodecs, JpegExifOrientationsThreeAndEightAndOne) {
  auto plain = decode(test::read_file(kJpegFixture));
  ASSERT_TRUE(plain);
  auto same = decode(jpeg_with_orientation(1, false));
  ASSERT_TRUE(same);
  EXPECT_EQ(same->values, plain->values);
  auto turned = decode(jpeg_with_orientation(3, false));  // 180°
  ASSERT_TRUE(turned);
  ASSERT_EQ(turned->cols, 64);
  for (int r = 0; r < 32; ++r)
    for (int c = 0; c < 64; ++c) ASSERT_EQ(turned->at(r, c), plain->at(31 - r, 63 - c));
  auto left = decode(jpeg_with_orientation(8, false));  // 90° counter-clockwise
  ASSERT_TRUE(left);
  ASSERT_EQ(left->cols, 32);
  ASSERT_EQ(left->rows, 64);
  // Viewed (x, y) shows stored (w − 1 − y, x): the stored top row becomes the left column.
  for (int y = 0; y < 64; y += 7)
    for (int x = 0; x < 32; x += 5) ASSERT_EQ(left->at(63 - y, x), plain->at(31 - x, 63 - y));
}

// A TIFF whose directory gives ImageWidth and ImageLength twice: LONG 30000, then SHORT 10.
std::string tiff_with_two_sizes() {
  std::string s = "II*";
  s += '\0';
  test::put_le32(s, 8);
  const int entries = 11;
  test::put_le16(s, entries);
  const std::uint32_t data = 8 + 2 + entries * 12 + 4;
  auto entry = [&](int tag, int type, std::uint32_t value) {
    test::put_le16(s, tag);
    test::put_le16(s, type);
    test::put_le32(s, 1);
    if (type == 3)
      test::put_le16(s, value), test::put_le16(s, 0);
    else
      test::put_le32(s, value);
  };
  entry(256, 4, 30000), entry(256, 3, 10), entry(257, 4, 30000), entry(257, 3, 10);
  entry(258, 3, 8), entry(259, 3, 1), entry(262, 3, 1), entry(273, 4, data);
  entry(277, 3, 1), entry(278, 4, 10), entry(279, 4, 100);
  test::put_le32(s, 0);
  s += std::string(100, '\x80');
  return s;
}

TEST(PictureCodecs, TiffWithTwoImageWidthTagsIsCheckedAtTheSizeTheDecoderUses) {
  // Issue 18: the header probe read the last tag (10 x 10) while libtiff decodes the first
  // (30000 x 30000 = 900 MP): the picture must be refused as too large, before any decoding.
  const std::string tiff = tiff_with_two_sizes();
  ASSERT_LT(tiff.size(), 1000u);
  auto header = read_image_header(std::as_bytes(std::span(tiff)), "two.tif");
  ASSERT_TRUE(header) << header.error().to_string();
  EXPECT_EQ(header->width, 30000);
  EXPECT_EQ(header->height, 30000);
  auto image = decode(tiff);
  ASSERT_FALSE(image);
  EXPECT_EQ(image.error().code, ErrorCode::too_large) << image.error().to_string();
  EXPECT_NE(image.error().message.find("30000 x 30000"), std::string::npos)
      << image.error().message;
}

TEST(PictureCodecs, PaletteAndTopDownBmp) {
  // 8-bit palette BMP, 3 x 2, top-down (negative height): palette 0 black, 1 white, 2 pure green.
  std::string s = "BM";
  const int row_bytes = 4;
  const std::uint32_t offset = 14 + 40 + 3 * 4;
  test::put_le32(s, offset + row_bytes * 2);
  test::put_le32(s, 0);
  test::put_le32(s, offset);
  test::put_le32(s, 40);
  test::put_le32(s, 3);
  test::put_le32(s, static_cast<std::uint32_t>(-2));
  test::put_le16(s, 1);
  test::put_le16(s, 8);
  test::put_le32(s, 0);
  test::put_le32(s, row_bytes * 2);
  test::put_le32(s, 0), test::put_le32(s, 0);
  test::put_le32(s, 3), test::put_le32(s, 0);
  for (std::uint32_t bgr : {0x000000u, 0xFFFFFFu, 0x00FF00u}) test::put_le32(s, bgr);
  s += std::string("\x00\x01\x02\x00", 4);  // top row: black, white, green
  s += std::string("\x02\x02\x01\x00", 4);  // bottom row
  auto image = decode(s);
  ASSERT_TRUE(image) << image.error().to_string();
  ASSERT_EQ(image->cols, 3);
  ASSERT_EQ(image->rows, 2);
  EXPECT_NEAR(image->at(1, 0), 0.0, 1e-6);  // top row is row 1
  EXPECT_NEAR(image->at(1, 1), 1.0, 1e-6);
  EXPECT_NEAR(image->at(1, 2), 0.7152, 1e-6);
  EXPECT_NEAR(image->at(0, 2), 1.0, 1e-6);
  s[offset + 1] = '\x09';  // a colour index past the table
  auto bad = decode(s);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::bad_format);
}

TEST(PictureCodecs, WritePngRoundTripsSixteenBitGrayAndEightBitRgba) {
  PngImage gray{7, 5, 1, 16, {}};
  for (int i = 0; i < 35; ++i) gray.samples.push_back(static_cast<std::uint16_t>(i * 1873));
  auto png = encode_png(gray);
  ASSERT_TRUE(png) << png.error().to_string();
  auto back = decode(*png);
  ASSERT_TRUE(back) << back.error().to_string();
  for (int t = 0; t < 5; ++t)
    for (int c = 0; c < 7; ++c) EXPECT_NEAR(back->at(4 - t, c), (t * 7 + c) * 1873 / 65535.0, 1e-7);

  PngImage rgba{2, 1, 4, 8, {255, 0, 0, 255, 0, 0, 255, 0}};  // opaque red, transparent blue
  auto with_alpha = decode(*encode_png(rgba, {.compression_level = 1, .huffman_only = true}));
  ASSERT_TRUE(with_alpha);
  EXPECT_EQ(with_alpha->mask, (std::vector<std::uint8_t>{1, 0}));
  EXPECT_NEAR(with_alpha->at(0, 0), 0.2126, 1e-6);
}

TEST(PictureCodecs, WritePngDeflatesSmoothPictures) {
  // A smooth 256 x 256 RGB ramp: stored it would be 196 KB; deflated it must be far smaller.
  PngImage ramp{256, 256, 3, 8, {}};
  for (int r = 0; r < 256; ++r)
    for (int c = 0; c < 256; ++c)
      for (int k = 0; k < 3; ++k)
        ramp.samples.push_back(static_cast<std::uint16_t>((r + c * k) % 256));
  auto png = encode_png(ramp);
  ASSERT_TRUE(png);
  EXPECT_LT(png->size(), 256u * 256 * 3 / 10);
  TempDir dir;
  ASSERT_TRUE(write_png(ramp, dir.file("ramp.png")));
  EXPECT_EQ(test::read_file(dir.file("ramp.png")), *png);
}

// Regression for the parallel scanline filtering: a 16-bit RGBA image of 6 MiB (several row bands)
// gives the same bytes on 1, 2 and 5 threads, and reads back sample for sample.
TEST(PictureCodecs, WritePngIsTheSameOnEveryThreadCountAndRoundTrips) {
  PngImage big{1024, 768, 4, 16, {}};
  for (int r = 0; r < big.height; ++r)
    for (int c = 0; c < big.width; ++c) {
      const auto v = static_cast<std::uint16_t>((r * 131 + c * c * 7) & 0xFFFF);
      for (int k = 0; k < 3; ++k) big.samples.push_back(v);
      big.samples.push_back((r + c) % 3 == 0 ? 0 : 65535);
    }
  std::vector<std::string> bytes;
  for (int threads : {1, 2, 5}) {
    const ThreadExecutor executor(threads);
    const ExecutorScope scope(executor);
    auto png = encode_png(big, {.compression_level = 1});
    ASSERT_TRUE(png) << png.error().to_string();
    bytes.push_back(*png);
  }
  EXPECT_EQ(bytes[0], bytes[1]);
  EXPECT_EQ(bytes[0], bytes[2]);
  auto back = decode(bytes[0]);
  ASSERT_TRUE(back) << back.error().to_string();
  ASSERT_EQ(back->rows, big.height);
  ASSERT_EQ(back->cols, big.width);
  for (int r = 0; r < big.height; r += 37)
    for (int c = 0; c < big.width; c += 11) {
      const std::size_t at = 4 * (static_cast<std::size_t>(r) * big.width + c);
      ASSERT_EQ(back->mask[static_cast<std::size_t>(big.height - 1 - r) * big.width + c],
                big.samples[at + 3] ? 1 : 0);
      if (big.samples[at + 3]) {
        ASSERT_NEAR(back->at(big.height - 1 - r, c), big.samples[at] / 65535.0, 1e-6);
      }
    }
}

TEST(PictureCodecs, WritePngRefusesBadImagesNamingTheProblem) {
  auto refuse = [](const PngImage& image, const PngWriteOptions& o, const std::string& words) {
    auto r = encode_png(image, o);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::invalid_argument);
    EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().message;
  };
  refuse(PngImage{0, 3, 1, 8, {}}, {}, "empty");
  refuse(PngImage{1, 1, 5, 8, {0, 0, 0, 0, 0}}, {}, "channels");
  refuse(PngImage{1, 1, 1, 12, {0}}, {}, "bit depth");
  refuse(PngImage{2, 1, 1, 8, {0}}, {}, "samples");
  refuse(PngImage{1, 1, 1, 8, {256}}, {}, "over 255");
  refuse(PngImage{1, 1, 1, 8, {0}}, {.compression_level = 10}, "compression level");
  auto unwritable = write_png(PngImage{1, 1, 1, 8, {0}}, "/nonexistent/dir/x.png");
  ASSERT_FALSE(unwritable);
  EXPECT_EQ(unwritable.error().code, ErrorCode::io_error);
  EXPECT_EQ(unwritable.error().file, "/nonexistent/dir/x.png");
}

}  // namespace
}  // namespace basso
