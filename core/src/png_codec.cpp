// PNG decoding through libpng (the reference implementation of ISO/IEC 15948) for image_io /
// heightmap_io, and write_png (encode_png is png_encode.cpp). libpng reports errors by longjmp,
// so the functions that call it keep only trivially destructible locals between setjmp and the
// libpng calls.
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "basso/base/parallel.h"
#include "basso/core/png_file.h"
#include "image_decode.h"

namespace basso {
namespace {

struct Reader {
  const std::byte* data;
  std::size_t size, pos;
  char message[200];
};

void read_bytes(png_structp png, png_bytep out, png_size_t n) {
  auto* r = static_cast<Reader*>(png_get_io_ptr(png));
  if (n > r->size - r->pos) png_error(png, "the file ends inside the image data");
  std::memcpy(out, r->data + r->pos, n);
  r->pos += n;
}

void on_error(png_structp png, png_const_charp text) {
  auto* r = static_cast<Reader*>(png_get_error_ptr(png));
  std::snprintf(r->message, sizeof r->message, "%s", text);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

struct Header {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, channels = 0;
};

// Reads the header and sets the transforms: palette → RGB, gray < 8 bit → 8 bit, tRNS → alpha,
// 16-bit samples big-endian as stored. Returns false on a libpng error.
bool read_header(png_structp png, png_infop info, Header& h) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  int depth = png_get_bit_depth(png, info);
  const int type = png_get_color_type(png, info);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  depth = png_get_bit_depth(png, info);
  h = {png_get_image_width(png, info), png_get_image_height(png, info), depth,
       png_get_channels(png, info)};
  return true;
}

bool read_rows(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

}  // namespace

namespace detail {

Result<DecodedPicture> decode_png(std::span<const std::byte> bytes, const DecodeLimits& limits) {
  const std::string name(limits.name);
  Reader reader{bytes.data(), bytes.size(), 0, {}};
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &reader, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return fail(ErrorCode::internal, "libpng could not start", name);
  }
  struct Cleanup {
    png_structp* png;
    png_infop* info;
    ~Cleanup() { png_destroy_read_struct(png, info, nullptr); }
  } cleanup{&png, &info};
  png_set_read_fn(png, &reader, read_bytes);
  png_set_user_limits(png, 0x7fffffff, 0x7fffffff);
  png_set_chunk_malloc_max(png, limits.max_alloc_bytes());
  Header h;
  if (!read_header(png, info, h))
    return fail(ErrorCode::bad_format, std::string("corrupt PNG data: ") + reader.message, name);
  if (auto ok = check_pixel_limit(limits.name, h.width, h.height, limits.max_megapixels); !ok)
    return std::unexpected(ok.error());
  if (h.channels < 1 || h.channels > 4 || (h.bit_depth != 8 && h.bit_depth != 16))
    return fail(ErrorCode::unsupported,
                "PNG layout of " + std::to_string(h.channels) + " channels at " +
                    std::to_string(h.bit_depth) + " bits",
                name);
  const std::size_t row_bytes = static_cast<std::size_t>(h.width) * h.channels * (h.bit_depth / 8);
  std::vector<unsigned char> raw(row_bytes * h.height);
  std::vector<png_bytep> rows(h.height);
  for (png_uint_32 r = 0; r < h.height; ++r) rows[r] = raw.data() + r * row_bytes;
  if (!read_rows(png, rows.data()))
    return fail(ErrorCode::bad_format, std::string("corrupt PNG data: ") + reader.message, name);

  DecodedPicture out;
  out.width = static_cast<int>(h.width);
  out.height = static_cast<int>(h.height);
  out.channels = h.channels;
  out.full_scale = h.bit_depth == 16 ? 65535.0f : 255.0f;
  out.samples.resize(static_cast<std::size_t>(h.width) * h.height * h.channels);
  const std::size_t row_samples = static_cast<std::size_t>(h.width) * h.channels;
  const bool wide = h.bit_depth == 16;
  parallel_for(static_cast<int>(h.height),
               [&](int r0, int r1, int) {
                 const std::size_t begin = static_cast<std::size_t>(r0) * row_samples;
                 const std::size_t end = static_cast<std::size_t>(r1) * row_samples;
                 float* samples = out.samples.data();
                 if (wide) {
                   for (std::size_t i = begin; i < end; ++i)
                     samples[i] = static_cast<float>((raw[2 * i] << 8) | raw[2 * i + 1]);
                 } else {
                   for (std::size_t i = begin; i < end; ++i) samples[i] = raw[i];
                 }
               },
               {.min_items_per_worker = 64});
  return out;
}

}  // namespace detail

Result<void> write_png(const PngImage& image, const std::string& path,
                       const PngWriteOptions& options) {
  auto png = encode_png(image, options);
  if (!png) {
    Error e = png.error();
    e.file = path;
    return std::unexpected(e);
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return fail(ErrorCode::io_error, "cannot open the PNG for writing", path);
  if (!out.write(png->data(), static_cast<std::streamsize>(png->size())) || !out.flush())
    return fail(ErrorCode::io_error, "writing the PNG failed", path);
  return {};
}

}  // namespace basso
