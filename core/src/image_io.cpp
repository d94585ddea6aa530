// Picture decoding: the header probe, the limits, and the format's own library (libpng,
// libjpeg-turbo, libtiff; BMP by hand) — see image_io.h for the contract.
#include "basso/core/image_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <utility>

#include "basso/base/parallel.h"
#include "image_decode.h"

namespace basso {
namespace {

// A decoded sample as a gray value in [0, 1]: scaled from full_scale, or (float samples) NaN → 0
// and clamped.
struct GrayValue {
  bool is_float;
  float unit;
  explicit GrayValue(float full_scale) : is_float(full_scale == 1.0f), unit(1.0f / full_scale) {}
  float operator()(float v) const {
    return is_float ? (std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f)) : v * unit;
  }
};

// A one-channel picture becomes a GrayImage in its own buffer: rows r and height − 1 − r swap
// (row 0 = bottom) and every sample is scaled — no second picture-sized buffer.
GrayImage gray_in_place(detail::DecodedPicture&& p) {
  GrayImage out;
  out.rows = p.height;
  out.cols = p.width;
  out.values = std::move(p.samples);
  const GrayValue value(p.full_scale);
  const int width = p.width, height = p.height;
  parallel_for((height + 1) / 2,
               [&](int r0, int r1, int) {
                 for (int r = r0; r < r1; ++r) {
                   float* top = out.values.data() + static_cast<std::size_t>(r) * width;
                   float* bottom =
                       out.values.data() + static_cast<std::size_t>(height - 1 - r) * width;
                   for (int c = 0; c < width; ++c) {
                     const float a = value(top[c]), b = value(bottom[c]);
                     top[c] = b;
                     bottom[c] = a;  // the middle row of an odd height: top == bottom, a == b
                   }
                 }
               },
               {.min_items_per_worker = 32});
  return out;
}

// A decoded 1..4-channel picture as a GrayImage, flipping rows (row 0 = bottom).
GrayImage to_gray(detail::DecodedPicture&& p) {
  if (p.channels == 1) return gray_in_place(std::move(p));
  GrayImage out(p.height, p.width);
  const int channels = p.channels;
  const bool alpha = channels == 2 || channels == 4;
  const GrayValue value(p.full_scale);
  if (alpha) out.mask.assign(out.size(), 0);
  parallel_for(p.height,
               [&](int r0, int r1, int) {
                 for (int r = r0; r < r1; ++r) {
                   const float* src =
                       p.samples.data() + static_cast<std::size_t>(r) * p.width * channels;
                   const int dst_row = p.height - 1 - r;
                   float* dst = out.values.data() + out.index(dst_row, 0);
                   for (int c = 0; c < p.width; ++c, src += channels) {
                     dst[c] = channels <= 2 ? value(src[0])
                                            : detail::kWeightR * value(src[0]) +
                                                  detail::kWeightG * value(src[1]) +
                                                  detail::kWeightB * value(src[2]);
                     if (alpha)
                       out.mask[out.index(dst_row, c)] = value(src[channels - 1]) >= 0.5f ? 1 : 0;
                   }
                 }
               },
               {.min_items_per_worker = 64});
  return out;
}

Result<void> check_options(const ImageLoadOptions& o, std::string_view name) {
  auto bad = [&](const char* field, double v) {
    Error e{ErrorCode::invalid_argument,
            "must be a finite number > 0 (got " + std::to_string(v) + ")", std::string(name)};
    e.field = field;
    return std::unexpected(e);
  };
  if (!std::isfinite(o.max_megapixels) || o.max_megapixels <= 0)
    return bad("max_megapixels", o.max_megapixels);
  if (!std::isfinite(o.max_file_mib) || o.max_file_mib <= 0)
    return bad("max_file_mib", o.max_file_mib);
  return {};
}

}  // namespace

Result<std::string> read_file_bytes(const std::string& path, std::size_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found)
    return fail(ErrorCode::file_not_found, "no such file", path);
  if (ec) return fail(ErrorCode::file_unreadable, "cannot inspect the file: " + ec.message(), path);
  if (fs::is_directory(status))
    return fail(ErrorCode::file_unreadable, "is a directory, not a file", path);
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return fail(ErrorCode::file_unreadable, "cannot open the file for reading (permissions?)",
                path);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return fail(ErrorCode::file_unreadable, "cannot determine the file size", path);
  if (static_cast<std::uintmax_t>(size) > max_bytes)
    return fail(ErrorCode::too_large,
                "file of " + std::to_string(size) + " bytes is over the limit of " +
                    std::to_string(max_bytes) + " bytes",
                path);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (size > 0 && !in.read(bytes.data(), size))
    return fail(ErrorCode::file_unreadable, "reading the file failed", path);
  return bytes;
}

namespace detail {

Result<void> check_pixel_limit(std::string_view name, double width, double height, double limit) {
  const double megapixels = width * height / 1e6;
  if (megapixels <= limit) return {};
  char text[160];
  std::snprintf(text, sizeof text,
                "%.0f x %.0f pixels = %.2f megapixels is over the limit of %g megapixels "
                "(raise max_megapixels / --max-megapixels, or scale the picture down)",
                width, height, megapixels, limit);
  return fail(ErrorCode::too_large, text, std::string(name));
}

Result<DecodedPicture> decode_checked(std::span<const std::byte> bytes, std::string_view name,
                                      const ImageLoadOptions& options) {
  if (auto ok = check_options(options, name); !ok) return std::unexpected(ok.error());
  auto header = read_image_header(bytes, name);
  if (!header) return std::unexpected(header.error());
  if (auto ok = check_pixel_limit(name, header->width, header->height, options.max_megapixels); !ok)
    return std::unexpected(ok.error());
  if (bytes.size() > static_cast<std::size_t>(INT32_MAX))
    return fail(ErrorCode::too_large, "encoded image over 2 GiB", std::string(name));

  const DecodeLimits limits{name, options.max_megapixels, options.jpeg_deblock};
  Result<DecodedPicture> out = [&] {
    switch (header->format) {
      case ImageFormat::png:
        return decode_png(bytes, limits);
      case ImageFormat::jpeg:
        return decode_jpeg(bytes, limits);
      case ImageFormat::tiff:
        return decode_tiff(bytes, limits);
      case ImageFormat::bmp:
        return decode_bmp(bytes, limits);
      case ImageFormat::unknown:
        break;
    }
    return Result<DecodedPicture>(
        fail(ErrorCode::bad_format, "unknown picture format", std::string(name)));
  }();
  if (!out) return out;
  out->header = *header;
  if (out->channels < 1 || out->channels > 4)
    return fail(ErrorCode::unsupported, std::to_string(out->channels) + " channels",
                std::string(name));
  return out;
}

Result<std::string> read_image_file(const std::string& path, const ImageLoadOptions& options) {
  if (auto ok = check_options(options, path); !ok) return std::unexpected(ok.error());
  const double max_bytes = options.max_file_mib * 1024.0 * 1024.0;
  return read_file_bytes(path,
                         max_bytes >= 1.8e19 ? SIZE_MAX : static_cast<std::size_t>(max_bytes));
}

}  // namespace detail

Result<GrayImage> decode_gray_image(std::span<const std::byte> bytes, std::string_view name,
                                    const ImageLoadOptions& options) {
  auto decoded = detail::decode_checked(bytes, name, options);
  if (!decoded) return std::unexpected(decoded.error());
  GrayImage image = to_gray(std::move(*decoded));
  if (!image.mask.empty() &&
      std::ranges::none_of(image.mask, [](std::uint8_t v) { return v != 0; }))
    return fail(ErrorCode::bad_format,
                "every pixel is transparent (alpha < 50 %): there is nothing to carve",
                std::string(name));
  return image;
}

Result<GrayImage> load_gray_image(const std::string& path, const ImageLoadOptions& options) {
  auto bytes = detail::read_image_file(path, options);
  if (!bytes) return std::unexpected(bytes.error());
  return decode_gray_image(std::as_bytes(std::span(*bytes)), path, options);
}

}  // namespace basso
