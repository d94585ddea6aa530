// append_zlib_huffman_only (deflate_huffman.h): RFC 1951 dynamic-Huffman blocks of literals, one
// code per block from its byte histogram (length-limited to 15 bits, §3.2.7), parts coded in
// parallel and joined at byte boundaries, then RFC 1950's header and Adler-32.

#include "deflate_huffman.h"

#include <libdeflate.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "basso/base/parallel.h"

namespace basso::detail {
namespace {

static_assert(std::endian::native == std::endian::little, "BitWriter stores words as bytes");

constexpr int kSymbols = 257;  // literals 0–255 and end-of-block (256)
constexpr int kEndOfBlock = 256;
constexpr int kMaxBits = 15;

// Deflate's bit order: values packed from the least significant bit up, bytes in order. The
// output must have 8 bytes of room past what is written (whole words are stored).
class BitWriter {
 public:
  explicit BitWriter(unsigned char* out) : out_(out) {}
  // n <= 32 bits of value.
  void put(std::uint32_t value, int n) {
    add(value, n);
    flush();
  }
  // At most 57 bits may be added after a flush, which leaves < 8 pending (three deflate codes
  // of <= 15 bits are 45).
  void add(std::uint32_t value, int n) {
    acc_ |= static_cast<std::uint64_t>(value) << bits_;
    bits_ += n;
  }
  // Stores the whole bytes pending (a full word, advancing by the bytes it holds).
  void flush() {
    std::memcpy(out_, &acc_, sizeof acc_);  // little-endian x86-64: lowest bits first
    const int bytes = bits_ >> 3;           // < 8: at most 7 + 45 bits are pending
    out_ += bytes;
    acc_ >>= 8 * bytes;
    bits_ &= 7;
  }
  // Pads with zero bits to a whole byte and writes what is pending.
  void align() {
    if (bits_ > 0) bits_ = 8;
    flush();
  }
  void byte(unsigned char b) { *out_++ = b; }  // only when aligned
  unsigned char* end() const { return out_; }

 private:
  unsigned char* out_;
  std::uint64_t acc_ = 0;
  int bits_ = 0;
};

// Huffman code lengths for freq (0 = unused): two-queue merge of the leaves sorted by weight;
// while the longest code exceeds kMaxBits, every weight is halved (kept >= 1) and the code built
// again — all weights 1 give lengths <= 9 for 257 symbols, so this ends.
std::array<std::uint8_t, kSymbols> code_lengths(std::array<std::uint32_t, kSymbols> freq) {
  std::array<std::uint8_t, kSymbols> length{};
  for (;;) {
    std::array<int, kSymbols> leaves{};
    int n = 0;
    for (int s = 0; s < kSymbols; ++s)
      if (freq[s] > 0) leaves[n++] = s;
    std::sort(leaves.begin(), leaves.begin() + n,
              [&](int a, int b) { return freq[a] != freq[b] ? freq[a] < freq[b] : a < b; });
    // Nodes 0..n−1 are the leaves in order, n.. the merged ones (weights ascend in both queues).
    std::array<std::uint64_t, 2 * kSymbols> weight{};
    std::array<int, 2 * kSymbols> parent{};
    for (int i = 0; i < n; ++i) weight[i] = freq[leaves[i]];
    int next_leaf = 0, next_inner = n, made = n;
    auto take = [&] {
      const bool leaf =
          next_leaf < n && (next_inner == made || weight[next_leaf] <= weight[next_inner]);
      return leaf ? next_leaf++ : next_inner++;
    };
    for (int k = 0; k < n - 1; ++k) {
      const int a = take(), b = take();
      weight[made] = weight[a] + weight[b];
      parent[a] = parent[b] = made;
      ++made;
    }
    std::array<int, 2 * kSymbols> depth{};
    int longest = 0;
    for (int i = made - 2; i >= 0; --i) {  // the root (made − 1) has depth 0
      depth[i] = depth[parent[i]] + 1;
      if (i < n) longest = std::max(longest, depth[i]);
    }
    if (longest <= kMaxBits) {
      length.fill(0);
      for (int i = 0; i < n; ++i)
        length[leaves[i]] = static_cast<std::uint8_t>(n == 1 ? 1 : depth[i]);
      return length;
    }
    for (std::uint32_t& f : freq)
      if (f > 0) f = (f >> 1) | 1u;
  }
}

// Canonical codes (§3.2.2), bit-reversed for the writer.
std::array<std::uint16_t, kSymbols> canonical_codes(
    const std::array<std::uint8_t, kSymbols>& length) {
  std::array<int, kMaxBits + 1> count{};
  for (const std::uint8_t l : length) ++count[l];
  count[0] = 0;
  std::array<int, kMaxBits + 1> next{};
  int code = 0;
  for (int bits = 1; bits <= kMaxBits; ++bits) {
    code = (code + count[bits - 1]) << 1;
    next[bits] = code;
  }
  std::array<std::uint16_t, kSymbols> codes{};
  for (int s = 0; s < kSymbols; ++s) {
    const int l = length[s];
    if (l == 0) continue;
    const int c = next[l]++;
    int reversed = 0;
    for (int b = 0; b < l; ++b) reversed |= ((c >> b) & 1) << (l - 1 - b);
    codes[s] = static_cast<std::uint16_t>(reversed);
  }
  return codes;
}

// One dynamic block (BTYPE 10) of data[0, size). The header sends HLIT = 257 literal/length
// lengths and HDIST = 2 distance lengths (both 1: a complete, unused code) through a
// code-length code that gives the symbols 0–15 four bits each (16–18 unused).
void write_block(const unsigned char* data, std::size_t size, bool final, BitWriter& out) {
  std::array<std::uint32_t, kSymbols> freq{};
  for (std::size_t i = 0; i < size; ++i) ++freq[data[i]];
  freq[kEndOfBlock] = 1;
  const std::array<std::uint8_t, kSymbols> length = code_lengths(freq);
  const std::array<std::uint16_t, kSymbols> code = canonical_codes(length);

  out.put(final ? 1 : 0, 1);
  out.put(2, 2);               // BTYPE 10: dynamic Huffman codes
  out.put(kSymbols - 257, 5);  // HLIT
  out.put(2 - 1, 5);           // HDIST
  out.put(19 - 4, 4);          // HCLEN: all 19 code-length code lengths follow
  static constexpr int order[19] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                    11, 4,  12, 3, 13, 2, 14, 1, 15};
  for (const int symbol : order) out.put(symbol < 16 ? 4 : 0, 3);
  // With 16 four-bit codes, code-length symbol s is sent as s itself, bit-reversed.
  auto put_length = [&](int l) {
    const int reversed = ((l & 1) << 3) | ((l & 2) << 1) | ((l & 4) >> 1) | ((l & 8) >> 3);
    out.put(static_cast<std::uint32_t>(reversed), 4);
  };
  for (int s = 0; s < kSymbols; ++s) put_length(length[s]);
  put_length(1);
  put_length(1);
  std::size_t i = 0;
  for (; i + 3 <= size; i += 3) {  // three codes (<= 45 bits) on top of < 8 pending, one flush
    out.add(code[data[i]], length[data[i]]);
    out.add(code[data[i + 1]], length[data[i + 1]]);
    out.add(code[data[i + 2]], length[data[i + 2]]);
    out.flush();
  }
  for (; i < size; ++i) out.put(code[data[i]], length[data[i]]);
  out.put(code[kEndOfBlock], length[kEndOfBlock]);
}

}  // namespace

void append_zlib_huffman_only(const unsigned char* data, std::size_t size, std::string& out,
                              std::size_t room_after) {
  constexpr std::size_t part_bytes = kHuffmanBlockBytes * kBlocksPerPart;
  const std::size_t parts = std::max<std::size_t>(1, (size + part_bytes - 1) / part_bytes);
  // A block's header is under 150 bytes; a literal takes at most 15 bits.
  constexpr std::size_t header_bound = 160;
  struct Coded {
    std::unique_ptr<unsigned char[]> bytes;  // uninitialised: only what is written is touched
    std::size_t size = 0;
  };
  std::vector<Coded> coded(parts);
  parallel_for(
      static_cast<int>(parts),
      [&](int p0, int p1, int) {
        for (int p = p0; p < p1; ++p) {
          const std::size_t begin = static_cast<std::size_t>(p) * part_bytes;
          const std::size_t end = std::min(size, begin + part_bytes);
          const bool last = static_cast<std::size_t>(p) + 1 == parts;
          Coded& part = coded[static_cast<std::size_t>(p)];
          // NOLINTNEXTLINE(cppcoreguidelines-avoid-c-arrays,modernize-avoid-c-arrays)
          part.bytes.reset(
              new unsigned char[(end - begin) * 2 + (kBlocksPerPart + 1) * header_bound + 8]);
          BitWriter bits(part.bytes.get());
          if (begin == end) {  // empty input: one final empty stored block
            bits.put(1, 3);
            bits.align();
            for (const unsigned char b : {0x00, 0x00, 0xFF, 0xFF}) bits.byte(b);
          }
          for (std::size_t b = begin; b < end; b += kHuffmanBlockBytes) {
            const std::size_t n = std::min(kHuffmanBlockBytes, end - b);
            write_block(data + b, n, last && b + n == end, bits);
          }
          if (!last) {  // an empty stored block (BTYPE 00) ends the part on a byte boundary
            bits.put(0, 3);
            bits.align();
            for (const unsigned char b : {0x00, 0x00, 0xFF, 0xFF}) bits.byte(b);
          }
          bits.align();
          part.size = static_cast<std::size_t>(bits.end() - part.bytes.get());
        }
      },
      {.chunk = 1});
  // Header, the parts at their offsets (copied in parallel), Adler-32 big-endian.
  std::vector<std::size_t> offset(parts + 1, 0);
  for (std::size_t p = 0; p < parts; ++p) offset[p + 1] = offset[p] + coded[p].size;
  const std::uint32_t adler = libdeflate_adler32(1, data, size);
  const std::size_t start = out.size();
  out.reserve(start + 2 + offset[parts] + 4 + room_after);
  out.resize_and_overwrite(start + 2 + offset[parts] + 4, [&](char* text, std::size_t n) {
    auto* bytes = reinterpret_cast<unsigned char*>(text) + start;
    bytes[0] = 0x78;  // CM 8 (deflate), CINFO 7 (32 KiB window)
    bytes[1] = 0x01;  // FLEVEL 0, FCHECK so that 0x7801 % 31 == 0
    parallel_for(static_cast<int>(parts),
                 [&](int p0, int p1, int) {
                   for (int p = p0; p < p1; ++p)
                     std::memcpy(bytes + 2 + offset[static_cast<std::size_t>(p)],
                                 coded[static_cast<std::size_t>(p)].bytes.get(),
                                 coded[static_cast<std::size_t>(p)].size);
                 },
                 {.min_items_per_worker = 2});
    unsigned char* tail = bytes + 2 + offset[parts];
    for (int k = 0; k < 4; ++k) tail[k] = static_cast<unsigned char>(adler >> (24 - 8 * k));
    return n;
  });
}

}  // namespace basso::detail
