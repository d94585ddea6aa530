#pragma once
// Picture input: PNG, JPEG, TIFF and BMP files (8- or 16-bit, gray or colour, with or without
// alpha) decoded into a GrayImage, the form relief algorithms take.
//
// Contract:
//  - Colour becomes luminance with Rec. 709 weights, Y = 0.2126 R + 0.7152 G + 0.0722 B, applied
//    to the stored (gamma-encoded) values; 8-bit values are divided by 255, 16-bit by 65535,
//    32-bit float TIFF samples are clamped to [0, 1].
//  - An alpha channel becomes GrayImage::mask: alpha >= 50 % → 1 (part), < 50 % → 0 (background).
//    Without alpha the mask is empty.
//  - Rows are flipped: row 0 of the result is the picture's bottom row (heightfield orientation).
//  - JPEG EXIF orientation is applied; other formats are taken as stored.
//  - The file's kind is decided by its first bytes, not its name; its dimensions are read from the
//    header and checked against max_megapixels BEFORE anything is decoded, so an image "bomb"
//    never allocates its pixel buffer. A PNG without its IEND chunk, a JPEG without its EOI marker
//    or a BMP shorter than its pixel array is reported as truncated.
//  - Every error names the file: file_not_found, file_unreadable (directory, permissions),
//    bad_format (empty, not an image, truncated, undecodable), too_large, unsupported, and
//    invalid_argument for bad options.

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "basso/base/error.h"
#include "basso/core/gray_image.h"

namespace basso {

struct ImageLoadOptions {
  // Largest accepted picture, in millions of pixels (width * height / 1e6). Default 64, range > 0.
  double max_megapixels = 64.0;
  // Largest accepted file, in MiB (read fully into memory before decoding). Default 1024, > 0.
  double max_file_mib = 1024.0;
  // JPEG only: smooth the 8 × 8 block edges of the decoded picture (basso/core/deblock.h), with
  // limits from the file's own luminance quantiser, before orientation and luminance. Default on.
  bool jpeg_deblock = true;
};

// The container formats basso reads, recognised by their magic bytes.
enum class ImageFormat { unknown, png, jpeg, tiff, bmp };
std::string_view to_string(ImageFormat format);

// What the header says, without decoding any pixels.
struct ImageHeader {
  ImageFormat format = ImageFormat::unknown;
  int width = 0;   // pixels
  int height = 0;  // pixels
};

// Reads the format and dimensions from the first bytes of an encoded image and checks that the
// container is complete (see the contract above). `name` is used in error messages.
Result<ImageHeader> read_image_header(std::span<const std::byte> bytes, std::string_view name);

// Decodes an encoded image held in memory (an upload, a file already read). `name` is used in
// error messages as the file name.
Result<GrayImage> decode_gray_image(std::span<const std::byte> bytes, std::string_view name,
                                    const ImageLoadOptions& options = {});

// Reads and decodes the picture file at `path`.
Result<GrayImage> load_gray_image(const std::string& path, const ImageLoadOptions& options = {});

// Reads a whole file into memory, with the same file errors as load_gray_image (file_not_found,
// file_unreadable for directories and unreadable files, too_large over max_bytes).
Result<std::string> read_file_bytes(const std::string& path, std::size_t max_bytes);

}  // namespace basso
