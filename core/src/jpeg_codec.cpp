// JPEG through libjpeg-turbo (ITU T.81 baseline and progressive), with the EXIF orientation tag
// (EXIF 2.32 §4.6.4, tag 0x0112 in IFD0 of the APP1 "Exif" segment) applied to the pixels.
// libjpeg reports errors by longjmp: the functions that call it keep only trivially
// destructible locals between setjmp and the libjpeg calls.
#include <cstdio>
// jpeglib.h needs size_t and FILE declared first.
#include <jpeglib.h>

#include <csetjmp>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "basso/core/deblock.h"
#include "fast_math.h"
#include "image_decode.h"

namespace basso::detail {
namespace {

struct ErrorManager {
  jpeg_error_mgr base;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void on_error(j_common_ptr cinfo) {
  auto* e = reinterpret_cast<ErrorManager*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, e->message);
  std::longjmp(e->jump, 1);
}

void on_message(j_common_ptr, int) {}  // warnings (e.g. premature end) are not printed

// EXIF orientation 1..8 from a saved APP1 marker, 1 (as stored) when absent or unreadable.
int exif_orientation(const jpeg_saved_marker_ptr markers) {
  for (jpeg_saved_marker_ptr m = markers; m != nullptr; m = m->next) {
    if (m->marker != JPEG_APP0 + 1 || m->data_length < 14 ||
        std::memcmp(m->data, "Exif\0\0", 6) != 0)
      continue;
    const unsigned char* t = m->data + 6;  // TIFF header
    const std::size_t n = m->data_length - 6;
    const bool little = t[0] == 'I';
    auto u16 = [&](std::size_t p) {
      return little ? t[p] | (t[p + 1] << 8) : (t[p] << 8) | t[p + 1];
    };
    auto u32 = [&](std::size_t p) {
      return little
                 ? static_cast<std::size_t>(u16(p)) | (static_cast<std::size_t>(u16(p + 2)) << 16)
                 : (static_cast<std::size_t>(u16(p)) << 16) | static_cast<std::size_t>(u16(p + 2));
    };
    const std::size_t ifd = u32(4);
    if (ifd + 2 > n) return 1;
    const auto entries = static_cast<std::size_t>(u16(ifd));
    for (std::size_t i = 0; i < entries && ifd + 2 + i * 12 + 12 <= n; ++i) {
      const std::size_t e = ifd + 2 + i * 12;
      if (u16(e) == 0x0112 && u16(e + 2) == 3) {
        const int v = u16(e + 8);
        return v >= 1 && v <= 8 ? v : 1;
      }
    }
  }
  return 1;
}

struct Layout {
  JDIMENSION width = 0, height = 0;
  int channels = 0, orientation = 1;  // channels: bytes per decoded pixel, 1 (gray) or 4 (RGBX)
  int dc_quantiser = 0;               // the luminance table's DC step, 0 when the file has none
};

bool read_header(jpeg_decompress_struct& cinfo, ErrorManager& err, const std::byte* data,
                 std::size_t size, Layout& out) {
  if (setjmp(err.jump)) return false;
  jpeg_mem_src(&cinfo, reinterpret_cast<const unsigned char*>(data),
               static_cast<unsigned long>(size));
  jpeg_save_markers(&cinfo, JPEG_APP0 + 1, 0xFFFF);
  jpeg_read_header(&cinfo, TRUE);
  // Gray stays gray; everything else (YCbCr, RGB, CMYK/YCCK as RGB where libjpeg-turbo can) → RGB,
  // as libjpeg-turbo's 4-byte RGBX pixels (a power-of-two stride, which the luminance loop
  // vectorises).
  cinfo.out_color_space = cinfo.jpeg_color_space == JCS_GRAYSCALE ? JCS_GRAYSCALE : JCS_EXT_RGBX;
  const JQUANT_TBL* luma = cinfo.quant_tbl_ptrs[0];
  out = {cinfo.image_width, cinfo.image_height, cinfo.out_color_space == JCS_GRAYSCALE ? 1 : 4,
         exif_orientation(cinfo.marker_list), luma != nullptr ? luma->quantval[0] : 0};
  return true;
}

// Decodes every scanline, up to kBatchRows at a time into `rows` (row_bytes each), and hands
// each batch to take(first_row, count, rows) before the next.
constexpr int kBatchRows = 16;

template <class Take>
bool read_pixels(jpeg_decompress_struct& cinfo, ErrorManager& err, unsigned char* rows,
                 std::size_t row_bytes, Take& take) {
  if (setjmp(err.jump)) return false;
  jpeg_start_decompress(&cinfo);
  JSAMPROW pointers[kBatchRows];
  for (int k = 0; k < kBatchRows; ++k) pointers[k] = rows + k * row_bytes;
  while (cinfo.output_scanline < cinfo.output_height) {
    const JDIMENSION first = cinfo.output_scanline;
    JDIMENSION got = 0;
    while (got < kBatchRows && cinfo.output_scanline < cinfo.output_height) {
      const JDIMENSION n = jpeg_read_scanlines(&cinfo, pointers + got, kBatchRows - got);
      if (n == 0) {  // only a suspending source stops; a memory source never should
        std::snprintf(err.message, sizeof err.message, "the decoder stopped at row %u",
                      first + got);
        return false;
      }
      got += n;
    }
    take(first, got, rows);
  }
  jpeg_finish_decompress(&cinfo);
  return true;
}

// One channel per pixel in 0..255: gray (1 byte a pixel) as stored, RGBX (4) as its Rec. 709
// luminance.
BASSO_VECTOR_CLONES
void to_luminance(const unsigned char* __restrict in, int bytes_per_pixel, std::size_t pixels,
                  float* __restrict out) {
  if (bytes_per_pixel == 1) {
    for (std::size_t i = 0; i < pixels; ++i) out[i] = in[i];
    return;
  }
  for (std::size_t i = 0; i < pixels; ++i)
    out[i] = kWeightR * static_cast<float>(in[4 * i]) +
             kWeightG * static_cast<float>(in[4 * i + 1]) +
             kWeightB * static_cast<float>(in[4 * i + 2]);
}

// The stored pixels turned the way EXIF orientation `o` says the picture is meant to be seen:
// 2 mirror, 3 rotate 180°, 4 flip, 5 transpose, 6 rotate 90° clockwise, 7 transverse,
// 8 rotate 90° counter-clockwise.
DecodedPicture oriented(const std::vector<float>& raw, int w, int h, int ch, int o) {
  const bool swap = o >= 5;
  DecodedPicture p;
  p.width = swap ? h : w;
  p.height = swap ? w : h;
  p.channels = ch;
  p.samples.resize(static_cast<std::size_t>(w) * h * ch);
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      int sx = x, sy = y;  // source pixel shown at (x, y)
      switch (o) {
        case 2:
          sx = w - 1 - x;
          break;
        case 3:
          sx = w - 1 - x, sy = h - 1 - y;
          break;
        case 4:
          sy = h - 1 - y;
          break;
        case 5:
          sx = y, sy = x;
          break;
        case 6:
          sx = y, sy = h - 1 - x;
          break;
        case 7:
          sx = w - 1 - y, sy = h - 1 - x;
          break;
        case 8:
          sx = w - 1 - y, sy = x;
          break;
        default:
          break;
      }
      const float* s = raw.data() + (static_cast<std::size_t>(sy) * w + sx) * ch;
      float* d = p.samples.data() + (static_cast<std::size_t>(y) * p.width + x) * ch;
      for (int k = 0; k < ch; ++k) d[k] = s[k];
    }
  return p;
}

}  // namespace

Result<DecodedPicture> decode_jpeg(std::span<const std::byte> bytes, const DecodeLimits& limits) {
  const std::string name(limits.name);
  jpeg_decompress_struct cinfo{};
  ErrorManager err{};
  cinfo.err = jpeg_std_error(&err.base);
  err.base.error_exit = on_error;
  err.base.emit_message = on_message;
  jpeg_create_decompress(&cinfo);
  struct Cleanup {
    jpeg_decompress_struct* c;
    ~Cleanup() { jpeg_destroy_decompress(c); }
  } cleanup{&cinfo};
  cinfo.mem->max_memory_to_use =
      static_cast<long>(std::min<std::size_t>(limits.max_alloc_bytes(), 0x7fffffff));
  Layout layout;
  if (!read_header(cinfo, err, bytes.data(), bytes.size(), layout))
    return fail(ErrorCode::bad_format, std::string("corrupt JPEG data: ") + err.message, name);
  if (auto ok = check_pixel_limit(limits.name, layout.width, layout.height, limits.max_megapixels);
      !ok)
    return std::unexpected(ok.error());
  const std::size_t row_bytes = static_cast<std::size_t>(layout.width) * layout.channels;
  const int w = static_cast<int>(layout.width), h = static_cast<int>(layout.height);
  std::vector<unsigned char> batch(row_bytes * kBatchRows);
  std::vector<float> stored(static_cast<std::size_t>(w) * h);
  auto take = [&](JDIMENSION first, JDIMENSION count, const unsigned char* rows) {
    to_luminance(rows, layout.channels, static_cast<std::size_t>(count) * w,
                 stored.data() + static_cast<std::size_t>(first) * w);
  };
  if (!read_pixels(cinfo, err, batch.data(), row_bytes, take))
    return fail(ErrorCode::bad_format, std::string("corrupt JPEG data: ") + err.message, name);
  if (limits.jpeg_deblock && layout.dc_quantiser > 0)  // in the coded orientation: blocks at (0, 0)
    deblock_8x8(stored, w, h, 1, jpeg_deblock_limits(layout.dc_quantiser));
  layout.channels = 1;
  DecodedPicture out;
  if (layout.orientation == 1) {
    out.width = w, out.height = h, out.channels = layout.channels;
    out.samples = std::move(stored);
  } else {
    out = oriented(stored, w, h, layout.channels, layout.orientation);
  }
  out.full_scale = 255.0f;
  return out;
}

}  // namespace basso::detail
