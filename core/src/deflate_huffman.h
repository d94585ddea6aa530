#pragma once
// A zlib stream (RFC 1950) whose deflate blocks (RFC 1951 §3.2.7) code literals only, with a
// dynamic Huffman code per 64 KiB block and no LZ77 matches, written in parallel parts. On the
// Sub-filtered scanlines of a 16-bit heightmap — noise in the low bytes, few repeats — it is about
// as small as zlib's level 6 (within 2.5 % of libdeflate's level 1, bench_stl_export) for 3–5×
// less CPU than libdeflate's level 1, and each part is coded on its own core (the "Huffman only"
// strategy of zlib's Z_HUFFMAN_ONLY, split as pigz splits: every part but the last ends with an
// empty stored block, so the parts are byte-aligned and simply concatenated).

#include <cstddef>
#include <string>

namespace basso::detail {

// Bytes of one deflate block; parts are kBlocksPerPart blocks. Fixed, so the stream does not
// depend on the number of workers.
inline constexpr std::size_t kHuffmanBlockBytes = std::size_t{1} << 16;
inline constexpr std::size_t kBlocksPerPart = 4;

// Appends the zlib stream of data[0, size) to `out`, leaving capacity for `room_after` more bytes
// (so that what the caller appends next does not move the stream): any inflater (zlib, libpng,
// libdeflate) restores the bytes exactly. Uses the current executor (basso/base/parallel.h).
void append_zlib_huffman_only(const unsigned char* data, std::size_t size, std::string& out,
                              std::size_t room_after = 0);

}  // namespace basso::detail
