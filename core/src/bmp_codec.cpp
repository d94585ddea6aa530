// BMP (Microsoft BITMAPCOREHEADER / BITMAPINFOHEADER / V4 / V5): uncompressed 1, 4, 8-bit
// palette, 16, 24 and 32-bit pixels, and BI_BITFIELDS masks for 16/32 bits (an alpha mask from a
// V4/V5 header becomes alpha). RLE-compressed files are refused as unsupported.
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

#include "image_decode.h"

namespace basso::detail {
namespace {

struct Reader {
  std::span<const std::byte> b;
  bool has(std::size_t pos, std::size_t n) const { return pos <= b.size() && n <= b.size() - pos; }
  std::uint32_t u8(std::size_t p) const { return std::to_integer<std::uint32_t>(b[p]); }
  std::uint32_t le16(std::size_t p) const { return u8(p) | (u8(p + 1) << 8); }
  std::uint32_t le32(std::size_t p) const { return le16(p) | (le16(p + 2) << 16); }
};

// A channel given by a bit mask, scaled to 0..255.
struct Mask {
  std::uint32_t mask = 0;
  int shift = 0, bits = 0;
  explicit Mask(std::uint32_t m = 0) : mask(m) {
    if (m != 0) shift = std::countr_zero(m), bits = std::popcount(m);
  }
  float get(std::uint32_t v) const {
    if (bits == 0) return 255.0f;
    const std::uint32_t x = (v & mask) >> shift;
    return static_cast<float>(x) * 255.0f / static_cast<float>((1ull << bits) - 1);
  }
};

struct Info {
  std::int64_t width = 0, height = 0;
  std::uint32_t bits = 0, compression = 0, colours = 0, dib = 0, offset = 0;
  bool top_down = false;
  Mask r, g, b, a;
};

std::unexpected<Error> bad(const std::string& name, const std::string& what) {
  return fail(ErrorCode::bad_format, "corrupt BMP: " + what, name);
}

}  // namespace

Result<DecodedPicture> decode_bmp(std::span<const std::byte> bytes, const DecodeLimits& limits) {
  const std::string name(limits.name);
  const Reader in{bytes};
  if (!in.has(0, 26)) return bad(name, "the header is cut short");
  Info h;
  h.offset = in.le32(10);
  h.dib = in.le32(14);
  if (h.dib == 12) {
    h.width = in.le16(18), h.height = in.le16(20), h.bits = in.le16(24);
  } else if (h.dib >= 40 && in.has(14, h.dib)) {
    h.width = static_cast<std::int32_t>(in.le32(18));
    h.height = static_cast<std::int32_t>(in.le32(22));
    h.bits = in.le16(28), h.compression = in.le32(30), h.colours = in.le32(46);
  } else {
    return bad(name, "unknown header size " + std::to_string(h.dib));
  }
  h.top_down = h.height < 0;
  if (h.top_down) h.height = -h.height;
  if (h.width <= 0 || h.height <= 0)
    return bad(name, "size " + std::to_string(h.width) + " x " + std::to_string(h.height));
  if (auto ok = check_pixel_limit(limits.name, static_cast<double>(h.width),
                                  static_cast<double>(h.height), limits.max_megapixels);
      !ok)
    return std::unexpected(ok.error());
  if (h.compression == 3 && (h.bits == 16 || h.bits == 32)) {  // BI_BITFIELDS
    const std::size_t at = h.dib >= 52 ? 54 : 14 + h.dib;      // in the header (V2+) or after it
    if (!in.has(at, 12)) return bad(name, "bit-field masks missing");
    h.r = Mask(in.le32(at)), h.g = Mask(in.le32(at + 4)), h.b = Mask(in.le32(at + 8));
    if (h.dib >= 56) h.a = Mask(in.le32(at + 12));
  } else if (h.compression != 0) {
    return fail(ErrorCode::unsupported,
                "compressed BMP (method " + std::to_string(h.compression) +
                    "); save it uncompressed, or as PNG",
                name);
  } else if (h.bits == 16) {
    h.r = Mask(0x7C00), h.g = Mask(0x03E0), h.b = Mask(0x001F);
  } else if (h.bits == 32) {
    h.r = Mask(0x00FF0000), h.g = Mask(0x0000FF00), h.b = Mask(0x000000FF);  // 4th byte unused
  }
  const bool palette = h.bits == 1 || h.bits == 4 || h.bits == 8;
  if (!palette && h.bits != 16 && h.bits != 24 && h.bits != 32)
    return fail(ErrorCode::unsupported, std::to_string(h.bits) + "-bit BMP pixels", name);
  const std::size_t entry = h.dib == 12 ? 3 : 4;
  const std::size_t palette_at = 14 + h.dib;
  const std::size_t palette_size = palette ? (h.colours ? h.colours : 1u << h.bits) : 0;
  if (palette && (palette_size > 256 || !in.has(palette_at, palette_size * entry)))
    return bad(name, "the colour table is cut short");

  const std::size_t row_bytes = ((static_cast<std::size_t>(h.width) * h.bits + 31) / 32) * 4;
  if (!in.has(h.offset, row_bytes * static_cast<std::size_t>(h.height)))
    return fail(ErrorCode::bad_format, "truncated BMP: the pixel array is cut short", name);
  DecodedPicture p;
  p.width = static_cast<int>(h.width);
  p.height = static_cast<int>(h.height);
  p.channels = h.a.bits ? 4 : 3;
  p.samples.resize(static_cast<std::size_t>(p.width) * p.height * p.channels);
  for (int y = 0; y < p.height; ++y) {
    const std::size_t row =
        h.offset + row_bytes * static_cast<std::size_t>(h.top_down ? y : p.height - 1 - y);
    float* out = p.samples.data() + static_cast<std::size_t>(y) * p.width * p.channels;
    for (int x = 0; x < p.width; ++x, out += p.channels) {
      if (palette) {
        const std::size_t bit = static_cast<std::size_t>(x) * h.bits;
        const std::uint32_t index =
            (in.u8(row + bit / 8) >> (8 - h.bits - bit % 8)) & ((1u << h.bits) - 1);
        if (index >= palette_size)
          return bad(name, "a pixel names colour " + std::to_string(index));
        const std::size_t e = palette_at + index * entry;
        out[0] = static_cast<float>(in.u8(e + 2)), out[1] = static_cast<float>(in.u8(e + 1));
        out[2] = static_cast<float>(in.u8(e));
      } else if (h.bits == 24) {
        const std::size_t e = row + static_cast<std::size_t>(x) * 3;
        out[0] = static_cast<float>(in.u8(e + 2)), out[1] = static_cast<float>(in.u8(e + 1));
        out[2] = static_cast<float>(in.u8(e));
      } else {
        const std::uint32_t v = h.bits == 16 ? in.le16(row + 2 * static_cast<std::size_t>(x))
                                             : in.le32(row + 4 * static_cast<std::size_t>(x));
        out[0] = h.r.get(v), out[1] = h.g.get(v), out[2] = h.b.get(v);
        if (p.channels == 4) out[3] = h.a.get(v);
      }
    }
  }
  return p;
}

}  // namespace basso::detail
