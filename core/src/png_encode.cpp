// encode_png (basso/core/png_file.h): PNG (ISO/IEC 15948) written directly — signature, IHDR, one
// IDAT holding the zlib stream of the filtered scanlines, IEND, each chunk with its CRC-32 —
// with libdeflate compressing the whole image in one call (about 3× faster than zlib at the same
// level on 16-bit heightmaps), or with the parallel Huffman-only deflate of deflate_huffman.h.
// Every scanline uses the Sub filter (§9.2: each byte minus the same byte of the pixel to its
// left), the cheapest filter and the best single one for smooth fields and previews.

#include <libdeflate.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "basso/base/parallel.h"
#include "basso/core/png_file.h"
#include "deflate_huffman.h"

namespace basso {
namespace {

void put_u32(std::string& out, std::uint32_t v) {
  const char b[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                     static_cast<char>(v >> 8), static_cast<char>(v)};
  out.append(b, 4);
}

// Length, type, data, CRC-32 of type and data (§5.3).
void put_chunk(std::string& out, const char type[4], const unsigned char* data, std::size_t size) {
  put_u32(out, static_cast<std::uint32_t>(size));
  const std::size_t type_at = out.size();
  out.append(type, 4);
  out.append(reinterpret_cast<const char*>(data), size);
  const auto crc = libdeflate_crc32(0, out.data() + type_at, size + 4);
  put_u32(out, static_cast<std::uint32_t>(crc));
}

// The scanlines as PNG stores them: a filter-type byte (1 = Sub) and the row's bytes, 16-bit
// samples big-endian, each byte minus the same byte of the pixel before it (0 before the row).
// Uninitialised storage: every byte is written (a fresh picture-sized buffer costs page faults,
// not a second pass).
struct Scanlines {
  std::unique_ptr<unsigned char[]> bytes;
  std::size_t size = 0;
};

Scanlines filtered_rows(const PngImage& image) {
  const auto channels = static_cast<std::size_t>(image.channels);
  const std::size_t row_samples = static_cast<std::size_t>(image.width) * channels;
  const std::size_t row_bytes = row_samples * static_cast<std::size_t>(image.bit_depth / 8);
  Scanlines out;
  out.size = (row_bytes + 1) * static_cast<std::size_t>(image.height);
  // NOLINTNEXTLINE(cppcoreguidelines-avoid-c-arrays,modernize-avoid-c-arrays)
  out.bytes.reset(new unsigned char[out.size]);
  const bool wide = image.bit_depth == 16;
  parallel_for(
      image.height,
      [&](int r0, int r1, int) {
        for (int r = r0; r < r1; ++r) {
          const std::uint16_t* s = image.samples.data() + static_cast<std::size_t>(r) * row_samples;
          unsigned char* line = out.bytes.get() + static_cast<std::size_t>(r) * (row_bytes + 1);
          *line++ = 1;  // Sub
          for (std::size_t i = 0; i < row_samples; ++i) {
            const std::uint16_t left = i >= channels ? s[i - channels] : 0;
            if (wide) {
              line[2 * i] = static_cast<unsigned char>((s[i] >> 8) - (left >> 8));
              line[2 * i + 1] = static_cast<unsigned char>((s[i] & 0xFF) - (left & 0xFF));
            } else {
              line[i] = static_cast<unsigned char>(s[i] - left);
            }
          }
        }
      },
      {.min_items_per_worker = std::max<std::size_t>(1, (std::size_t{1} << 18) / (row_bytes + 1))});
  return out;
}

struct CompressorDeleter {
  void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};

}  // namespace

Result<std::string> encode_png(const PngImage& image, const PngWriteOptions& o) {
  auto bad = [](std::string message) {
    return fail(ErrorCode::invalid_argument, std::move(message));
  };
  if (image.width < 1 || image.height < 1 || image.width > 0x7fffffff / 8)
    return bad("PNG image is empty (" + std::to_string(image.width) + " x " +
               std::to_string(image.height) + ")");
  if (image.channels < 1 || image.channels > 4) return bad("PNG channels must be 1 to 4");
  if (image.bit_depth != 8 && image.bit_depth != 16) return bad("PNG bit depth must be 8 or 16");
  if (o.compression_level < 0 || o.compression_level > 9)
    return bad("PNG compression level must be in [0, 9]");
  const std::size_t count = static_cast<std::size_t>(image.width) * image.height * image.channels;
  if (image.samples.size() != count)
    return bad("PNG image holds " + std::to_string(image.samples.size()) + " samples, needs " +
               std::to_string(count));
  if (image.bit_depth == 8)
    for (const std::uint16_t v : image.samples)
      if (v > 255) return bad("PNG 8-bit sample " + std::to_string(v) + " over 255");

  static const int color_types[] = {0, 0, 4, 2, 6};  // gray, gray+alpha, RGB, RGBA (§11.2.2)
  unsigned char ihdr[13] = {};
  for (int k = 0; k < 4; ++k) {
    ihdr[k] = static_cast<unsigned char>(static_cast<std::uint32_t>(image.width) >> (24 - 8 * k));
    ihdr[4 + k] =
        static_cast<unsigned char>(static_cast<std::uint32_t>(image.height) >> (24 - 8 * k));
  }
  ihdr[8] = static_cast<unsigned char>(image.bit_depth);
  ihdr[9] = static_cast<unsigned char>(color_types[image.channels]);  // compression, filter
  // method and interlace (bytes 10–12) are 0: deflate, adaptive filtering, no interlace.
  std::string out;
  out.append("\x89PNG\r\n\x1a\n", 8);
  put_chunk(out, "IHDR", ihdr, sizeof ihdr);

  // IDAT: its length is known once the zlib stream is written in place after it.
  const Scanlines lines = filtered_rows(image);
  const std::size_t length_at = out.size();
  out.append(4, '\0');
  out.append("IDAT", 4);
  const std::size_t data_at = out.size();
  constexpr std::size_t trailer = 4 + 12;  // IDAT's CRC and the IEND chunk, appended after it
  if (o.huffman_only) {
    detail::append_zlib_huffman_only(lines.bytes.get(), lines.size, out, trailer);
  } else {
    // zlib levels 0–9 onto libdeflate's 0–12 (0 stored, 1 fastest, 6 default, 9 → 12 smallest).
    const int level =
        o.compression_level <= 6 ? o.compression_level : 6 + 2 * (o.compression_level - 6);
    std::unique_ptr<libdeflate_compressor, CompressorDeleter> compressor(
        libdeflate_alloc_compressor(level));
    if (!compressor) return fail(ErrorCode::internal, "libdeflate could not start");
    const std::size_t bound = libdeflate_zlib_compress_bound(compressor.get(), lines.size);
    std::size_t written = 0;
    out.reserve(data_at + bound + trailer);
    out.resize_and_overwrite(data_at + bound, [&](char* p, std::size_t) {
      written = libdeflate_zlib_compress(compressor.get(), lines.bytes.get(), lines.size,
                                         p + data_at, bound);
      return data_at + written;
    });
    if (written == 0) return fail(ErrorCode::internal, "PNG encoding failed: deflate overflowed");
  }
  const std::size_t data_size = out.size() - data_at;
  for (int k = 0; k < 4; ++k)
    out[length_at + static_cast<std::size_t>(k)] =
        static_cast<char>(static_cast<std::uint32_t>(data_size) >> (24 - 8 * k));
  put_u32(out,
          static_cast<std::uint32_t>(libdeflate_crc32(0, out.data() + data_at - 4, data_size + 4)));
  put_chunk(out, "IEND", nullptr, 0);
  return out;
}

}  // namespace basso
