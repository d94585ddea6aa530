// Header probing for the picture formats basso reads: the format from the magic bytes, the
// dimensions from the header, and a completeness check — all without decoding pixels, so size
// limits hold before a decoder allocates anything. Sources: PNG spec (ISO/IEC 15948) §5,
// JPEG (ITU T.81) Annex B, BMP (Microsoft BITMAPINFOHEADER), TIFF 6.0 §2.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>

#include "basso/core/image_io.h"

namespace basso {
namespace {

struct Bytes {
  std::span<const std::byte> data;
  std::size_t size() const { return data.size(); }
  bool has(std::size_t pos, std::size_t n) const { return pos <= size() && n <= size() - pos; }
  std::uint8_t u8(std::size_t pos) const { return std::to_integer<std::uint8_t>(data[pos]); }
  std::uint32_t be16(std::size_t p) const { return (u8(p) << 8) | u8(p + 1); }
  std::uint32_t be32(std::size_t p) const { return (be16(p) << 16) | be16(p + 2); }
  std::uint32_t le16(std::size_t p) const { return u8(p) | (u8(p + 1) << 8); }
  std::uint32_t le32(std::size_t p) const { return le16(p) | (le16(p + 2) << 16); }
  bool starts_with(const char* magic, std::size_t n) const {
    return has(0, n) && std::memcmp(data.data(), magic, n) == 0;
  }
};

std::unexpected<Error> bad(std::string_view name, const std::string& what) {
  return fail(ErrorCode::bad_format, what, std::string(name));
}

Result<ImageHeader> checked(ImageHeader h, std::string_view name) {
  if (h.width <= 0 || h.height <= 0)
    return bad(name, std::string(to_string(h.format)) + " header gives a size of " +
                         std::to_string(h.width) + " x " + std::to_string(h.height) + " pixels");
  return h;
}

// PNG: signature, IHDR first, then chunks (length, type, data, CRC) up to IEND.
Result<ImageHeader> png_header(const Bytes& b, std::string_view name) {
  if (!b.has(8, 25) || b.be32(8) != 13 || std::memcmp(b.data.data() + 12, "IHDR", 4) != 0)
    return bad(name, "truncated PNG: the IHDR header chunk is missing or cut short");
  ImageHeader h{ImageFormat::png, static_cast<int>(std::min<std::uint32_t>(b.be32(16), INT32_MAX)),
                static_cast<int>(std::min<std::uint32_t>(b.be32(20), INT32_MAX))};
  std::size_t pos = 8;
  for (;;) {
    if (!b.has(pos, 12)) return bad(name, "truncated PNG: the file ends before its IEND chunk");
    const std::size_t length = b.be32(pos);
    if (!b.has(pos + 12, length))
      return bad(name, "truncated PNG: a chunk runs past the end of the file (" +
                           std::to_string(b.size()) + " bytes)");
    if (std::memcmp(b.data.data() + pos + 4, "IEND", 4) == 0) break;
    pos += 12 + length;
  }
  return checked(h, name);
}

// JPEG: SOI, then marker segments; the frame header (SOFn) holds the size; the entropy-coded
// data after SOS must end with an EOI marker (FF D9), else the file was cut short.
Result<ImageHeader> jpeg_header(const Bytes& b, std::string_view name) {
  std::size_t pos = 2;
  std::optional<ImageHeader> h;
  while (!h) {
    while (b.has(pos, 1) && b.u8(pos) == 0xFF && b.has(pos + 1, 1) && b.u8(pos + 1) == 0xFF) ++pos;
    if (!b.has(pos, 4)) return bad(name, "truncated JPEG: the file ends inside its header");
    if (b.u8(pos) != 0xFF) return bad(name, "corrupt JPEG: expected a marker in the header");
    const std::uint8_t marker = b.u8(pos + 1);
    if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {
      pos += 2;  // stand-alone markers carry no length
      continue;
    }
    if (marker == 0xD9 || marker == 0xDA)
      return bad(name, "corrupt JPEG: no frame header (SOF) before the image data");
    const std::size_t length = b.be16(pos + 2);
    if (length < 2 || !b.has(pos + 2, length))
      return bad(name, "truncated JPEG: a header segment runs past the end of the file");
    const bool sof =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (length < 7) return bad(name, "corrupt JPEG: frame header too short");
      h = ImageHeader{ImageFormat::jpeg, static_cast<int>(b.be16(pos + 7)),
                      static_cast<int>(b.be16(pos + 5))};
    }
    pos += 2 + length;
  }
  bool eoi = false;
  for (std::size_t p = b.size(); p-- > pos + 1;) {
    if (b.u8(p - 1) == 0xFF && b.u8(p) == 0xD9) {
      eoi = true;
      break;
    }
  }
  if (!eoi) return bad(name, "truncated JPEG: the end-of-image marker (FF D9) is missing");
  return checked(*h, name);
}

// BMP: BITMAPFILEHEADER (14 bytes) then a core (12-byte) or info (>= 40-byte) header.
Result<ImageHeader> bmp_header(const Bytes& b, std::string_view name) {
  if (!b.has(0, 26)) return bad(name, "truncated BMP: the header is cut short");
  const std::uint32_t pixel_offset = b.le32(10);
  const std::uint32_t dib_size = b.le32(14);
  std::int64_t width = 0, height = 0, bits = 0, compression = 0;
  if (dib_size == 12) {
    width = b.le16(18);
    height = b.le16(20);
    bits = b.has(24, 2) ? b.le16(24) : 0;
  } else if (dib_size >= 40 && b.has(0, 34)) {
    width = static_cast<std::int32_t>(b.le32(18));
    height = static_cast<std::int32_t>(b.le32(22));  // negative: stored top-down
    bits = b.le16(28);
    compression = b.le32(30);
  } else {
    return bad(name, "corrupt BMP: unknown header size " + std::to_string(dib_size));
  }
  if (height < 0) height = -height;
  if (width > INT32_MAX || height > INT32_MAX) width = height = 0;
  ImageHeader h{ImageFormat::bmp, static_cast<int>(width), static_cast<int>(height)};
  if (compression == 0 && bits > 0 && width > 0) {  // uncompressed: rows padded to 4 bytes
    const std::uint64_t row_bytes = ((static_cast<std::uint64_t>(width) * bits + 31) / 32) * 4;
    if (static_cast<std::uint64_t>(pixel_offset) + row_bytes * height > b.size())
      return bad(name, "truncated BMP: the pixel array needs " +
                           std::to_string(pixel_offset + row_bytes * height) + " bytes, file has " +
                           std::to_string(b.size()));
  }
  return checked(h, name);
}

// TIFF: byte order mark, first IFD offset, then 12-byte entries; tags 256/257 give the size.
Result<ImageHeader> tiff_header(const Bytes& b, std::string_view name) {
  const bool little = b.u8(0) == 'I';
  auto u16 = [&](std::size_t p) { return little ? b.le16(p) : b.be16(p); };
  auto u32 = [&](std::size_t p) { return little ? b.le32(p) : b.be32(p); };
  const std::size_t ifd = u32(4);
  if (!b.has(ifd, 2)) return bad(name, "truncated TIFF: the first directory is past the end");
  const std::size_t entries = u16(ifd);
  if (!b.has(ifd + 2, entries * 12)) return bad(name, "truncated TIFF: the directory is cut short");
  ImageHeader h{ImageFormat::tiff, 0, 0};
  for (std::size_t i = 0; i < entries; ++i) {
    const std::size_t e = ifd + 2 + i * 12;
    const std::uint32_t tag = u16(e), type = u16(e + 2);
    const std::uint32_t value = type == 3 ? u16(e + 8) : u32(e + 8);
    if (type != 3 && type != 4) continue;
    // A tag given twice (issue 18): keep the larger value, so that the limit holds whichever
    // one the decoder uses (the decoder's own reading is checked again in tiff_codec.cpp).
    const int v = static_cast<int>(std::min<std::uint32_t>(value, INT32_MAX));
    if (tag == 256) h.width = std::max(h.width, v);
    if (tag == 257) h.height = std::max(h.height, v);
  }
  return checked(h, name);
}

std::string describe_start(const Bytes& b) {
  std::string out;
  for (std::size_t i = 0; i < std::min<std::size_t>(b.size(), 8); ++i) {
    const std::uint8_t c = b.u8(i);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789ABCDEF";
      out += std::string("\\x") + hex[c >> 4] + hex[c & 15];
    }
  }
  return out;
}

}  // namespace

std::string_view to_string(ImageFormat format) {
  switch (format) {
    case ImageFormat::png:
      return "PNG";
    case ImageFormat::jpeg:
      return "JPEG";
    case ImageFormat::tiff:
      return "TIFF";
    case ImageFormat::bmp:
      return "BMP";
    case ImageFormat::unknown:
      break;
  }
  return "unknown";
}

Result<ImageHeader> read_image_header(std::span<const std::byte> bytes, std::string_view name) {
  const Bytes b{bytes};
  if (b.size() == 0)
    return bad(name, "the file is empty (0 bytes); expected a PNG, JPEG, TIFF or BMP image");
  if (b.starts_with("\x89PNG\r\n\x1a\n", 8)) return png_header(b, name);
  if (b.has(0, 3) && b.u8(0) == 0xFF && b.u8(1) == 0xD8 && b.u8(2) == 0xFF)
    return jpeg_header(b, name);
  if (b.starts_with("BM", 2)) return bmp_header(b, name);
  if (b.starts_with("II*\0", 4) || b.starts_with("MM\0*", 4)) {
    if (!b.has(0, 8)) return bad(name, "truncated TIFF: the header is cut short");
    return tiff_header(b, name);
  }
  if (b.starts_with("\x89PNG", 4)) return bad(name, "truncated PNG: the signature is cut short");
  return bad(name, "not a PNG, JPEG, TIFF or BMP image (the file starts with \"" +
                       describe_start(b) + "\")");
}

}  // namespace basso
