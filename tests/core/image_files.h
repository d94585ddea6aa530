#pragma once
// Test helpers: hand-written encoders for PNG (stored deflate), BMP (24-bit) and TIFF
// (uncompressed baseline), independent of OpenCV, so tests know every byte of what the loaders
// read; plus file read/write helpers and (from tests/support/temp_dir.h) test::TempDir.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/temp_dir.h"

namespace basso::test {

// Samples top row first, channels interleaved (gray, gray+alpha, RGB, RGBA); bits 8 or 16.
struct RawPicture {
  int width = 0, height = 0, channels = 1, bits = 8;
  std::vector<std::uint16_t> samples;
  RawPicture(int w, int h, int ch, int b)
      : width(w),
        height(h),
        channels(ch),
        bits(b),
        samples(static_cast<std::size_t>(w) * h * ch, 0) {}
  std::uint16_t& at(int row_from_top, int col, int channel = 0) {
    return samples[(static_cast<std::size_t>(row_from_top) * width + col) * channels + channel];
  }
};

inline void put_be32(std::string& s, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) s += static_cast<char>((v >> shift) & 0xFF);
}
inline void put_le16(std::string& s, std::uint32_t v) {
  s += static_cast<char>(v & 0xFF);
  s += static_cast<char>((v >> 8) & 0xFF);
}
inline void put_le32(std::string& s, std::uint32_t v) {
  put_le16(s, v & 0xFFFF);
  put_le16(s, v >> 16);
}

inline std::uint32_t crc32(const std::string& data) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char byte : data) {
    crc ^= byte;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

// PNG (ISO/IEC 15948): IHDR, one IDAT holding a zlib stream of stored (uncompressed) deflate
// blocks with filter type 0 on every row, IEND.
inline std::string encode_png(const RawPicture& p) {
  static const int color_type[] = {0, 0, 4, 2, 6};
  std::string raw;
  const int bytes_per_sample = p.bits / 8;
  for (int r = 0; r < p.height; ++r) {
    raw += '\0';
    for (int i = 0; i < p.width * p.channels; ++i) {
      const std::uint16_t v = p.samples[static_cast<std::size_t>(r) * p.width * p.channels + i];
      if (bytes_per_sample == 2) raw += static_cast<char>(v >> 8);
      raw += static_cast<char>(v & 0xFF);
    }
  }
  std::string z = "\x78\x01";
  for (std::size_t pos = 0; pos < raw.size() || pos == 0;) {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - pos);
    const bool last = pos + n >= raw.size();
    z += static_cast<char>(last ? 1 : 0);
    put_le16(z, static_cast<std::uint32_t>(n));
    put_le16(z, static_cast<std::uint32_t>(~n & 0xFFFF));
    z += raw.substr(pos, n);
    pos += n;
    if (last) break;
  }
  std::uint32_t a = 1, b = 0;
  for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
  put_be32(z, (b << 16) | a);

  std::string png = "\x89PNG\r\n\x1a\n";
  auto chunk = [&](const char* type, const std::string& data) {
    put_be32(png, static_cast<std::uint32_t>(data.size()));
    const std::string body = std::string(type, 4) + data;
    png += body;
    put_be32(png, crc32(body));
  };
  std::string ihdr;
  put_be32(ihdr, static_cast<std::uint32_t>(p.width));
  put_be32(ihdr, static_cast<std::uint32_t>(p.height));
  ihdr += static_cast<char>(p.bits);
  ihdr += static_cast<char>(color_type[p.channels]);
  ihdr += std::string(3, '\0');
  chunk("IHDR", ihdr);
  chunk("IDAT", z);
  chunk("IEND", "");
  return png;
}

// 24-bit BMP (BITMAPINFOHEADER), bottom-up rows, B G R order, rows padded to 4 bytes.
// `p` must be 8-bit RGB.
inline std::string encode_bmp(const RawPicture& p) {
  const int row_bytes = (p.width * 3 + 3) / 4 * 4;
  std::string s = "BM";
  put_le32(s, static_cast<std::uint32_t>(54 + row_bytes * p.height));
  put_le32(s, 0);
  put_le32(s, 54);
  put_le32(s, 40);
  put_le32(s, static_cast<std::uint32_t>(p.width));
  put_le32(s, static_cast<std::uint32_t>(p.height));
  put_le16(s, 1);
  put_le16(s, 24);
  for (int i = 0; i < 6; ++i) put_le32(s, 0);
  for (int r = p.height - 1; r >= 0; --r) {
    std::string row;
    for (int c = 0; c < p.width; ++c)
      for (int ch = 2; ch >= 0; --ch)
        row += static_cast<char>(p.samples[(static_cast<std::size_t>(r) * p.width + c) * 3 + ch]);
    row.resize(row_bytes, '\0');
    s += row;
  }
  return s;
}

// Uncompressed little-endian baseline TIFF (TIFF 6.0 §§2-8), one strip; gray or RGB, 8/16-bit.
inline std::string encode_tiff(const RawPicture& p) {
  const int n_entries = 10;
  const std::uint32_t ifd_size = 2 + n_entries * 12 + 4;
  const std::uint32_t bits_offset = 8 + ifd_size;
  const std::uint32_t data_offset = bits_offset + 8;
  const std::uint32_t data_bytes = static_cast<std::uint32_t>(p.samples.size() * (p.bits / 8));
  std::string s = "II*";
  s += '\0';
  put_le32(s, 8);
  put_le16(s, n_entries);
  auto entry = [&](int tag, int type, std::uint32_t count, std::uint32_t value) {
    put_le16(s, tag);
    put_le16(s, type);
    put_le32(s, count);
    if (type == 3 && count == 1)
      put_le16(s, value), put_le16(s, 0);
    else
      put_le32(s, value);
  };
  const bool rgb = p.channels == 3;
  entry(256, 4, 1, p.width);
  entry(257, 4, 1, p.height);
  entry(258, 3, p.channels, rgb ? bits_offset : p.bits);
  entry(259, 3, 1, 1);            // no compression
  entry(262, 3, 1, rgb ? 2 : 1);  // RGB or BlackIsZero
  entry(273, 4, 1, data_offset);  // strip offset
  entry(277, 3, 1, p.channels);   // samples per pixel
  entry(278, 4, 1, p.height);     // rows per strip
  entry(279, 4, 1, data_bytes);   // strip byte count
  entry(284, 3, 1, 1);            // chunky
  put_le32(s, 0);                 // no next IFD
  for (int i = 0; i < 4; ++i) put_le16(s, i < 3 ? p.bits : 0);
  for (std::uint16_t v : p.samples) {
    if (p.bits == 16)
      put_le16(s, v);
    else
      s += static_cast<char>(v);
  }
  return s;
}

inline void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace basso::test
