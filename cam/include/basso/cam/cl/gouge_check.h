#pragma once
// Exact gouge test of straight cutter moves against a sampled heightfield.
//
// A move from a to b is gouge-free iff for every field sample q within the cutter's reach of the
// move, swept(q) >= f(q), where swept(q) is the lowest point of the cutter swept along the move
// above q — dry_run.h's swept envelope, computed by the same kernel (swept_cutter_height). The
// CL at the samples a move passes is not enough: between samples 0.1 mm apart the CL of a steep
// wall can jump by millimetres, and the straight move between two CL points cuts into the wall.
//
// Raising either end of a move only raises its swept envelope (monotone), so a move can always be
// repaired by lifting it. Cost: samples are skipped in blocks of 16 along a row with an exact
// lower bound (the lowest tip height of the positions along the move within reach of the block,
// plus the profile at the block's least distance from the move), so only samples that could be
// touched reach the kernel. For a ball of radius R moving along X (every raster pass move) the
// swept height at a sample at along t and across p, rho = sqrt(R^2 - p^2), is at least the free
// minimum
//     min over w of [z(t + w) + R - sqrt(rho^2 - w^2)] = z(t) + R - sqrt(1 + m^2) rho
// (z(t) = z0 + m t, the move's height extended linearly; the minimiser is w* = -m rho /
// sqrt(1 + m^2)), with equality where t + w* lies on the move. It follows the move's slope, so
// samples under a sloped move near the surface are skipped too; only those near the contact reach
// the kernel. The bounds are tried first on tiles of 4 rows and blocks of 16 (their maximum
// height, their least |across|), then per row and block, then per sample (gouge_scan_ball_x.cpp).

#include <span>
#include <vector>

#include "basso/cam/cl/cl_map.h"
#include "basso/cam/tool.h"
#include "basso/cam/toolpath.h"
#include "basso/core/heightfield.h"

namespace basso::cam {

namespace detail {
struct CutterShape;
struct SegmentSweep;
}  // namespace detail

struct GougeCheckOptions {
  // What lies beyond the field: stock_top = lattice points outside the field are material at z = 0;
  // open_air = nothing there. Default open_air.
  BorderMode border = BorderMode::open_air;
  // Every sample counts as f(q) + stock_to_leave_mm (the real tool must stay that far above it
  // vertically), mm, >= 0, default 0.
  double stock_to_leave_mm = 0.0;
};

// A lattice point of the field (it may lie outside the field, under BorderMode::stock_top).
struct FieldSample {
  int row = 0, col = 0;
};

// Checks many moves against one field (keeps block maxima of the field; holds references to the
// field and a copy of the tool, so the field must outlive the checker). The tool must be valid.
class GougeChecker {
 public:
  GougeChecker(const Heightfield& field, const Tool& tool, const GougeCheckOptions& options = {});

  // max(0, max over samples q within reach of the move of [f(q) - swept(q)]) in mm: 0 means
  // gouge-free (compare with a tolerance such as 1e-6 mm: heights are float).
  double gouge_mm(const Point3& a, const Point3& b) const;

  // The same value, faster, for a move whose two ends are known to be gouge-free positions (the
  // tool standing at a, or at b, cuts no sample: e.g. at or above the CL there). Then only samples
  // whose swept height can dip below both ends' are visited: along the move, z(s) + h(|q - P(s)|)
  // is convex, and it is monotone from an end where the distance to q grows and z does not fall;
  // for a ball (h'(r) >= r / R) also beyond the upper end by more than slope * R.
  double gouge_between_clear_ends_mm(const Point3& a, const Point3& b) const;

  // gouge_between_clear_ends_mm(a, b) <= tol_mm, the same answer, for ends that are gouge-free
  // positions up to tol_mm (as every raster pass vertex is: at or above its float CL, or on a
  // verified move). A ball moving along X is mostly decided without the scan: a sample whose
  // lowest swept point is at an end is swept by the tool standing there (clear); at every other
  // sample the swept height is the free minimum z(t) + R - sqrt(1 + m^2) rho exactly, so the move
  // is clear when those samples clear it, and not when one of them is cut deeper than tol_mm
  // (that sample's kernel value, which the scan would find too); otherwise the scan decides.
  bool clear_between_clear_ends(const Point3& a, const Point3& b, double tol_mm) const;

  // The same value for a move whose start a is known to be a gouge-free position (b need not be:
  // the end of an arc's check chord whose predecessor passed): only the start's half of the
  // window above bounds the samples visited.
  double gouge_from_clear_start_mm(const Point3& a, const Point3& b) const;

  // The samples at which the move a -> b gouges (f(q) > swept(q)), for testing raised versions
  // of it: a move with the same XY ends whose heights are at or above a -> b's at every XY point
  // (an end or a vertex lifted) can gouge only there, since raising positions only raises the
  // swept envelope.
  std::vector<FieldSample> gouging_samples(const Point3& a, const Point3& b) const;

  // gouge_mm(a, b) (or gouge_between_clear_ends_mm with clear_ends) over `samples` only: the same
  // value, up to float rounding, when a -> b is a raised version of the move `samples` came from
  // (every other sample has f <= swept there). Lifting by bisection then costs one scan.
  double gouge_on_mm(const Point3& a, const Point3& b, bool clear_ends,
                     std::span<const FieldSample> samples) const;

  const Tool& tool() const { return tool_; }

 private:
  const Heightfield* field_;
  Tool tool_;
  GougeCheckOptions options_;
  std::vector<float> block_max_;  // per row, max height over blocks of kBlock samples
  std::vector<float> tile_max_;   // per kTileRows rows, the max of their block maxima
  int blocks_per_row_ = 0;
  // Ball: rho = sqrt(R^2 - (k pitch)^2) + 1e-7 for rows k = 0, 1, ... pitches off a move on a
  // lattice row (rounded up: gouge_scan_ball_x.cpp's proof takes it as an upper bound).
  std::vector<double> ball_rho_;
  static constexpr int kBlock = 16;
  static constexpr int kTileRows = 4;
  enum class ClearEnds { none, start, both };  // which ends are known gouge-free
  // decide_tol >= 0: only whether the value is <= decide_tol matters (any value on its side may
  // be returned: clear_between_clear_ends).
  double scan(const Point3& a, const Point3& b, ClearEnds ends,
              std::vector<FieldSample>* gouging = nullptr, double decide_tol = -1.0) const;
  // The part of scan for a ball moving along X (gouge_scan_ball_x.cpp): rows r0..r1, columns
  // col_lo..col_hi, along window (lo_a, hi_a); both_clear: both ends are gouge-free positions;
  // decide_tol as scan's.
  struct Window {
    int r0 = 0, r1 = -1, col_lo = 0, col_hi = -1;
    double lo_a = 0, hi_a = 0;
    bool both_clear = false;
    double decide_tol = -1.0;
  };
  double scan_ball_x(const detail::SegmentSweep& sweep, double bx0, double bx1, const Window& win,
                     std::vector<FieldSample>* gouging) const;
};

// One move: GougeChecker(field, tool).gouge_mm(a, b) (builds the block maxima each call).
double segment_gouge_mm(const Heightfield& field, const Tool& tool, const Point3& a,
                        const Point3& b, const GougeCheckOptions& options = {});

}  // namespace basso::cam
