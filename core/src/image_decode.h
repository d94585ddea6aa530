#pragma once
// Private to basso_core: the checked OpenCV decode shared by image_io.cpp (pictures) and
// heightmap_io.cpp (16-bit heightmaps, which need the raw samples, not luminance).

#include <span>
#include <string_view>

#include <opencv2/core.hpp>

#include "basso/base/error.h"
#include "basso/core/image_io.h"

namespace basso::detail {

struct DecodedImage {
  ImageHeader header;
  cv::Mat pixels;  // as stored: 1-4 channels (B, G, R, A order), CV_8U / CV_16U / CV_32F
};

// Header check, pixel limit (before decoding), then cv::imdecode; errors name `name`.
Result<DecodedImage> decode_checked(std::span<const std::byte> bytes, std::string_view name,
                                    const ImageLoadOptions& options);

// Reads the file at `path` within options.max_file_mib.
Result<std::string> read_image_file(const std::string& path, const ImageLoadOptions& options);

}  // namespace basso::detail
