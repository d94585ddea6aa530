#pragma once
// Private to basso_core: the checked picture decode shared by image_io.cpp (pictures) and
// heightmap_io.cpp (16-bit heightmaps, which need the raw samples, not luminance), and the
// per-format decoders behind it (png_codec.cpp, jpeg_codec.cpp, tiff_codec.cpp, bmp_codec.cpp).

#include <algorithm>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "basso/base/error.h"
#include "basso/core/image_io.h"

namespace basso::detail {

// Rec. 709 luma weights (ITU-R BT.709-6, item 3.2): a colour picture's gray level.
inline constexpr float kWeightR = 0.2126f, kWeightG = 0.7152f, kWeightB = 0.0722f;

// A decoded picture as stored (a colour JPEG as its luminance, see decode_jpeg): samples
// interleaved gray / gray+alpha / RGB / RGBA, top row first, each the raw stored value (0..255,
// 0..65535, or a float sample) held in a float (exact for integers up to 2^24). `full_scale` is the
// value of white / opaque (255, 65535 or 1).
struct DecodedPicture {
  ImageHeader header;
  int width = 0, height = 0;
  int channels = 1;           // 1..4
  float full_scale = 255.0f;  // 255 (8-bit), 65535 (16-bit), 1 (float samples)
  std::vector<float> samples;
  float at(int row_from_top, int col, int channel) const {
    return samples[(static_cast<std::size_t>(row_from_top) * width + col) * channels + channel];
  }
};

// What a decoder may allocate: the pixel limit (checked with the sizes the decoder itself reads)
// and a byte cap on any single allocation inside the codec library.
struct DecodeLimits {
  std::string_view name;       // for error messages
  double max_megapixels = 64;  // ImageLoadOptions::max_megapixels
  bool jpeg_deblock = true;    // ImageLoadOptions::jpeg_deblock
  std::size_t max_alloc_bytes() const {
    return static_cast<std::size_t>(std::min(max_megapixels * 1e6 * 16.0 + 64e6, 1.6e10));
  }
};

// too_large naming `name` when width × height is over the limit.
Result<void> check_pixel_limit(std::string_view name, double width, double height, double limit);

Result<DecodedPicture> decode_png(std::span<const std::byte> bytes, const DecodeLimits& limits);
// A colour JPEG comes back as one channel, its luminance in 0..255 (the Rec. 709 weights of the
// decoded RGB): the only thing callers read of it, converted while decoding (no RGB copy), and
// the channel the deblocking thresholds (from the luminance quantiser) are meant for.
Result<DecodedPicture> decode_jpeg(std::span<const std::byte> bytes, const DecodeLimits& limits);
Result<DecodedPicture> decode_tiff(std::span<const std::byte> bytes, const DecodeLimits& limits);
Result<DecodedPicture> decode_bmp(std::span<const std::byte> bytes, const DecodeLimits& limits);

// Header check, pixel limit (before decoding, and again with the decoder's own sizes), then the
// format's decoder; errors name `name`.
Result<DecodedPicture> decode_checked(std::span<const std::byte> bytes, std::string_view name,
                                      const ImageLoadOptions& options);

// Reads the file at `path` within options.max_file_mib.
Result<std::string> read_image_file(const std::string& path, const ImageLoadOptions& options);

}  // namespace basso::detail
