// write_png's Huffman-only deflate (PngWriteOptions::huffman_only, core/src/deflate_huffman.h),
// read back by libpng's zlib: exact round trips on random pictures of every size class (one
// block, several blocks, several parallel parts, empty-ish), byte distributions that force the
// 15-bit length limit, the same bytes on every thread count, and the size claim of the
// heightmap writer against libdeflate's level 1.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "basso/base/parallel.h"
#include "basso/core/image_io.h"
#include "basso/core/png_file.h"

namespace basso {
namespace {

Result<GrayImage> decode(const std::string& bytes) {
  return decode_gray_image(std::as_bytes(std::span(bytes)), "picture", {});
}

enum class Spread { uniform, geometric, constant };

// width × height gray samples at `bits` (8 or 16). geometric: value k with probability ∝ 2^−k,
// so a 64 KiB block's Huffman code would need codes far longer than deflate's 15 bits.
PngImage random_picture(int width, int height, int bits, Spread spread, std::uint32_t seed) {
  std::mt19937 rng(seed);
  const int top = bits == 8 ? 255 : 65535;
  std::uniform_int_distribution<int> uniform(0, top);
  std::geometric_distribution<int> geometric(0.5);
  PngImage m{width, height, 1, bits, {}};
  for (int i = 0; i < width * height; ++i) {
    int v = 77;
    if (spread == Spread::uniform) v = uniform(rng);
    if (spread == Spread::geometric) v = std::min(top, geometric(rng));
    m.samples.push_back(static_cast<std::uint16_t>(v));
  }
  return m;
}

void expect_round_trip(const PngImage& m) {
  auto png = encode_png(m, {.huffman_only = true});
  ASSERT_TRUE(png) << png.error().to_string();
  auto back = decode(*png);
  ASSERT_TRUE(back) << back.error().to_string() << " (" << m.width << " x " << m.height << ")";
  ASSERT_EQ(back->rows, m.height);
  ASSERT_EQ(back->cols, m.width);
  const double top = m.bit_depth == 8 ? 255.0 : 65535.0;
  for (int r = 0; r < m.height; ++r)  // PNG row r is the picture's row height − 1 − r
    for (int c = 0; c < m.width; ++c)
      ASSERT_EQ(std::lround(back->at(m.height - 1 - r, c) * top),
                m.samples[static_cast<std::size_t>(r) * m.width + c])
          << "row " << r << ", column " << c << " of " << m.width << " x " << m.height;
}

TEST(PngHuffmanOnly, RoundTripsEveryRandomPictureExactly) {
  struct Size {
    int width, height;
  };
  // 1 byte of data per row + the samples: one block, exactly around a 64 KiB block, several
  // blocks, and several parts of four blocks.
  const Size sizes[] = {{1, 1}, {3, 7}, {255, 256}, {256, 256}, {300, 400}, {1000, 700}};
  std::uint32_t seed = 1;
  for (const Size s : sizes)
    for (const int bits : {8, 16})
      for (const Spread spread : {Spread::uniform, Spread::geometric, Spread::constant})
        expect_round_trip(random_picture(s.width, s.height, bits, spread, seed++));
}

TEST(PngHuffmanOnly, GivesTheSameBytesOnEveryThreadCount) {
  const PngImage m = random_picture(1200, 900, 16, Spread::geometric, 42);
  std::vector<std::string> bytes;
  for (const int threads : {1, 2, 5}) {
    const ThreadExecutor executor(threads);
    const ExecutorScope scope(executor);
    auto png = encode_png(m, {.huffman_only = true});
    ASSERT_TRUE(png) << png.error().to_string();
    bytes.push_back(*png);
  }
  EXPECT_EQ(bytes[0], bytes[1]);
  EXPECT_EQ(bytes[0], bytes[2]);
}

// The heightmap writer's claim (png_file.h): on a relief-like 16-bit field — a smooth form with
// noise in the low bits — Huffman only is about as small as libdeflate's fastest level (within
// 5 %; on real reliefs it is smaller, docs/performance.md).
TEST(PngHuffmanOnly, IsAboutAsSmallAsLevelOneOnANoisySixteenBitField) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 40.0);
  PngImage field{512, 512, 1, 16, {}};
  for (int r = 0; r < field.height; ++r)
    for (int c = 0; c < field.width; ++c) {
      const double form = 30000.0 + 20000.0 * std::sin(r * 0.02) * std::cos(c * 0.013);
      field.samples.push_back(
          static_cast<std::uint16_t>(std::clamp(form + noise(rng), 0.0, 65535.0)));
    }
  auto huffman = encode_png(field, {.huffman_only = true});
  auto level_one = encode_png(field, {.compression_level = 1});
  ASSERT_TRUE(huffman && level_one);
  EXPECT_LE(huffman->size(), level_one->size() * 105 / 100);
  EXPECT_LT(huffman->size(), field.samples.size() * 2);  // it does compress
  expect_round_trip(field);
}

}  // namespace
}  // namespace basso
