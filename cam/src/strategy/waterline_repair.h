#pragma once
// Private to basso_cam: the waterline's gouge repair. Marching squares puts a loop vertex where
// the CL, interpolated linearly along a grid edge, equals z; the exact CL there may be higher
// (between two samples a steep wall's CL can jump by millimetres: at a cliff of the field's edge,
// at the stock edge in stock-top mode, at a wall) and a straight segment between two vertices on
// the contour can cut a convex wall between them. These functions make every move of a loop
// gouge-free by the exact swept criterion of gouge_check.h (GougeChecker::gouge_mm).

#include <algorithm>
#include <vector>

#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/toolpath.h"
#include "basso/core/heightfield.h"

namespace basso::cam::detail {

// Largest gouge (mm) a waterline move may have: the field heights and the CL are float (about
// 2e-7 mm of rounding at a few mm), as the raster strategy allows (raster_passes.cpp).
constexpr double kWaterlineGougeTolMm = 3e-7;

// The exact CL at a point: the lowest tip height at which the tool standing there cuts no sample
// (each counted as f + stock_to_leave; outside the field material at z = 0 in stock-top mode,
// nothing in open air), by the reach rule of gouge_check's kernel (a sample at the rim counts).
// So max(0, at(x, y) - z) is GougeChecker::gouge_mm of the tool standing at (x, y, z), with its
// value: the repair's root finding needs the CL, not only whether it cuts. With rim_pad_mm > 0
// it is the CL of the tool dilated by that much (its Minkowski sum with a disc of that radius,
// profile h(d - pad)): the highest CL within that distance of the point, so a position clear for
// it stays clear for the tool when moved by less — G-code rounding, beside a cliff or a steep wall.
class PointCl {
 public:
  PointCl(const Heightfield& field, const Tool& tool, const GougeCheckOptions& options);
  double at(double x, double y, double rim_pad_mm = 0.0) const;

 private:
  const Heightfield* field_;
  Tool tool_;
  double radius_ = 0, stock_to_leave_ = 0;
  bool stock_top_ = false;
  static constexpr int kTile = 8;
  int tile_rows_ = 0, tile_cols_ = 0;
  std::vector<float> tile_max_;  // the highest sample of each kTile x kTile tile
  std::vector<float> run_max_;   // the highest sample of each row's kTile-sample run (per tile)
};

// The tests a repair needs: the exact swept test of moves, and the CL at points for the tool
// dilated by `margin`. Beside a cliff (the CL drops by millimetres where the rim leaves a high
// sample) or a near-vertical wall a sideways error of a micrometre — G-code rounds to 0.5 um at 3
// decimals — would cut millimetres, so loop points keep `margin` off them; on gentle slopes the
// dilation moves them by a negligible margin times the slope.
struct LoopChecks {
  const GougeChecker& moves;
  const PointCl& points;
  double margin = 0.0;  // mm, >= 0
  double pitch = 0.1;   // the field's pitch, mm
  // Gouge of the dilated tool standing at p (>= the exact one).
  double gouge_at(const Point3& p) const {
    return std::max(0.0, points.at(p.x, p.y, margin) - p.z);
  }
  // The move a→b, between positions gouge_at passes, keeps `margin` off cliffs: within a pitch,
  // the dilated tool at its midpoint; longer, the tool dilated by half the move more at its
  // midpoint (which covers the whole move), else (when `sample`) the dilated tool at every quarter
  // pitch along the move.
  bool clear_of_cliffs(const Point3& a, const Point3& b, bool sample = true) const;
};

// A link between two loop points: exactly gouge-free and clear of cliffs.
bool robust_clear(const LoopChecks& check, const Point3& a, const Point3& b);

// A marching-squares vertex with the end of its grid edge on the low side (CL <= z there).
struct ContourVertex {
  Point3 p;
  double low_x = 0.0, low_y = 0.0;
};
using VertexLoop = std::vector<ContourVertex>;  // closed: front().p == back().p

// The loops of iso_contours (same order, orientation and points) with each vertex's edge.
std::vector<VertexLoop> iso_contour_vertices(const Heightfield& cl, double z, double outside_mm);

// Which side of a loop is free of material: iso-contours of a CL map keep CL > z on their left
// (push_right = true); offset loops of a distance map keep the blocked side on their right.
struct RepairOptions {
  double tolerance_mm = 0.01;  // chord tolerance of the simplification, mm (>= 0; 0 = none)
  bool free_on_right = true;   // the side a split segment's midpoint may move to
  // A chord of a convex wall cuts it by its sagitta times the wall's slope (a few um); such a
  // chord keeps its ends at z and gets a midpoint raised by the least lift up to this, mm.
  double lift_cap_mm = 0.0025;
};

// The contour loop made gouge-free at height z: each vertex the tool would cut at slides along
// its grid edge towards the low end to the exact contour (regula falsi on the dilated tool's CL,
// so beside a cliff it stops `margin` short of it); a vertex
// that cannot is lifted by its gouge. Then the loop is simplified (chords verified exactly, or
// with a midpoint lifted by at most lift_cap_mm) and every remaining segment that gouges gets such
// a lifted midpoint, or is split at a midpoint moved to the free side (a wall's corner), or,
// failing that, bridged: raised by exactly its gouge (the least uniform lift), with vertical moves
// at its ends. The result is closed; every move of it is gouge-free.
std::vector<Point3> repair_contour(const VertexLoop& loop, const LoopChecks& check,
                                   const RepairOptions& options);

// A loop without edge information (offset loops): empty when a vertex would cut (the loop is left
// out), else simplified and repaired like repair_contour.
std::vector<Point3> repair_loop(const std::vector<Point3>& loop, const LoopChecks& check,
                                const RepairOptions& options);

// The offset loops of one level (waterline.h clearing_loops) before any gouge check: iso-contours
// of the distance to the blocked samples at stepover, 2 stepover, ..., at height z, with the
// blocked side on their right.
std::vector<std::vector<Point3>> offset_loop_candidates(const Heightfield& cl, int r0, int c0,
                                                        int rows, int cols, double z,
                                                        double stepover_mm);

}  // namespace basso::cam::detail
