// write_png: a minimal PNG encoder (RGB, 8 bits, stored deflate blocks, CRC-32 and Adler-32 as
// in RFC 2083 / RFC 1950-1951), so that cam needs no image library.

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "basso/cam/simulate/dry_run_output.h"

namespace basso::cam {
namespace {

std::uint32_t crc32(const std::uint8_t* data, std::size_t n, std::uint32_t crc = 0xffffffffu) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xff] ^ (crc >> 8);
  return crc;
}

void put32(std::string& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out += static_cast<char>((v >> s) & 0xff);
}

void chunk(std::string& out, const char* type, const std::string& data) {
  put32(out, static_cast<std::uint32_t>(data.size()));
  std::string body = std::string(type, 4) + data;
  out += body;
  put32(out, crc32(reinterpret_cast<const std::uint8_t*>(body.data()), body.size()) ^ 0xffffffffu);
}

}  // namespace

Result<void> write_png(const RgbImage& image, const std::string& path) {
  if (image.rows <= 0 || image.cols <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.rows) * image.cols * 3)
    return fail(ErrorCode::invalid_argument, "image is empty or its pixel buffer has the wrong size", path);
  // Raw scanlines with filter byte 0.
  std::string raw;
  const std::size_t stride = static_cast<std::size_t>(image.cols) * 3;
  raw.reserve((stride + 1) * image.rows);
  for (int r = 0; r < image.rows; ++r) {
    raw += '\0';
    raw.append(reinterpret_cast<const char*>(&image.pixels[r * stride]), stride);
  }
  // zlib stream of stored blocks (at most 65535 bytes each).
  std::string z = "\x78\x01";
  for (std::size_t pos = 0; pos < raw.size() || pos == 0;) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - pos);
    const bool last = pos + n >= raw.size();
    z += static_cast<char>(last ? 1 : 0);
    z += static_cast<char>(n & 0xff);
    z += static_cast<char>(n >> 8);
    z += static_cast<char>(~n & 0xff);
    z += static_cast<char>((~n >> 8) & 0xff);
    z.append(raw, pos, n);
    pos += n;
    if (last) break;
  }
  std::uint32_t a = 1, b = 0;
  for (unsigned char ch : raw) {
    a = (a + ch) % 65521;
    b = (b + a) % 65521;
  }
  put32(z, (b << 16) | a);

  std::string png = "\x89PNG\r\n\x1a\n";
  std::string header;
  put32(header, static_cast<std::uint32_t>(image.cols));
  put32(header, static_cast<std::uint32_t>(image.rows));
  header += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit RGB, deflate, no filter, no interlace
  chunk(png, "IHDR", header);
  chunk(png, "IDAT", z);
  chunk(png, "IEND", "");
  std::ofstream out(path, std::ios::binary);
  if (!out) return fail(ErrorCode::io_error, "cannot open the PNG for writing", path);
  out.write(png.data(), static_cast<std::streamsize>(png.size()));
  if (!out) return fail(ErrorCode::io_error, "writing the PNG failed", path);
  return {};
}

}  // namespace basso::cam
