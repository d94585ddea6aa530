#pragma once
// PNG output for every picture basso writes (heightmaps, shaded previews, dry-run error maps):
// 8- or 16-bit gray, gray+alpha, RGB or RGBA, deflate-compressed by libdeflate (or basso's own
// parallel Huffman-only deflate).

#include <cstdint>
#include <string>
#include <vector>

#include "basso/base/error.h"

namespace basso {

struct PngImage {
  int width = 0;      // pixels, >= 1
  int height = 0;     // pixels, >= 1
  int channels = 1;   // 1 gray, 2 gray+alpha, 3 RGB, 4 RGBA
  int bit_depth = 8;  // 8 or 16
  // width × height × channels samples, top row first, channels interleaved; each in
  // [0, 2^bit_depth − 1].
  std::vector<std::uint16_t> samples;
};

struct PngWriteOptions {
  // zlib compression level: 0 = stored, 1 = fastest, 9 = smallest. Default 6 (zlib's default),
  // range [0, 9].
  int compression_level = 6;
  // Deflate with Huffman codes only, no LZ77 matches, coded on every core
  // (core/src/deflate_huffman.h): on the noisy low bytes of 16-bit heightmaps within a few % of
  // level 1's size for 3–5× less CPU; compression_level is then unused. Default false.
  bool huffman_only = false;
};

// The PNG file's bytes. Errors: invalid_argument (empty image, wrong sample count, channels or
// bit depth out of range, a sample over 2^bit_depth − 1, compression level out of range).
Result<std::string> encode_png(const PngImage& image, const PngWriteOptions& options = {});

// encode_png written to `path`; io_error names the file when it cannot be written.
Result<void> write_png(const PngImage& image, const std::string& path,
                       const PngWriteOptions& options = {});

}  // namespace basso
