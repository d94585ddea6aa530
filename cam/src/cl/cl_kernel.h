#pragma once
// The drop-cutter kernel on the lattice: for each row offset dy in [-reach, reach] a chord of
// half-width w(dy) and the amounts g(dx, dy) = h_s(d) - s to subtract from the field, so that
// CL(p) = max over the chords of [ f(p + (dx, dy)) - g(dx, dy) ]  (cl_map.h gives the contract).
// Private to basso_cam.

#include <cstddef>
#include <memory>
#include <vector>

#include "basso/cam/tool.h"

namespace basso::cam::detail {

// Width of one pruning block of a chord, in samples (= the SIMD width of the evaluator), and the
// number of consecutive blocks bounded together as a group (a coarser first test).
inline constexpr int kClBlock = 16;
inline constexpr int kClGroupBlocks = 4;
inline constexpr int kClGroup = kClBlock * kClGroupBlocks;

struct ClKernel {
  int reach = 0;                         // largest |dx|, |dy| inside the disc, samples
  std::vector<int> half_width;           // w(dy) at index dy + reach; -1 = empty chord
  std::vector<std::size_t> chord_start;  // g of chord dy at chord_start[dy + reach] + dx + w(dy)
  std::vector<float> g;                  // amounts to subtract, see above
  // Pruning blocks: chord dy's dx range [-w, w] is cut into blocks of kClBlock samples from -w
  // upward; the last one is moved left to end at w (overlapping its neighbour) so every block is
  // full, unless the chord is shorter than a block. Blocks of chord dy are
  // [block_start[dy + reach], block_start[dy + reach + 1]).
  std::vector<std::size_t> block_start;  // 2 * reach + 2 entries
  std::vector<int> block_first_dx;       // first dx of each block
  std::vector<int> block_end_dx;         // one past the last dx of each block
  std::vector<float> block_min;          // least g over each block's samples
  // 1 when the block is full and g is the same over it (flat cutters, the bull's flat bottom):
  // then its contribution is exactly (max of f over the block) - g, no per-sample work.
  std::vector<unsigned char> block_flat;
  // Groups of up to kClGroupBlocks consecutive blocks of a chord, spanning at most kClGroup dx
  // from group_first_dx. Groups of chord dy are [group_start[dy + reach], group_start[dy + reach
  // + 1]); group j holds blocks [group_block[j], group_block[j + 1]) (one more entry at the end).
  std::vector<std::size_t> group_start;  // 2 * reach + 2 entries
  std::vector<std::size_t> group_block;  // first block of each group, plus the total at the end
  std::vector<int> group_first_dx;
  std::vector<float> group_min;           // least g over the group
  std::vector<unsigned char> group_flat;  // spans exactly kClGroup dx with constant g
};

// Builds (or returns a cached copy of) the kernel of `tool` (valid) at `pitch_mm` with stock to
// leave `stock_mm` >= 0. Thread-safe.
std::shared_ptr<const ClKernel> cl_kernel(const Tool& tool, double pitch_mm, double stock_mm);

// Lattice reach in samples for radius_mm at pitch_mm (the 1e-9 mm rim tolerance of cl_map.h).
int cl_reach(double radius_mm, double pitch_mm);

}  // namespace basso::cam::detail
