#pragma once
// Waterline (contour) finishing: at each Z level the closed iso-contours {CL = z} of the CL map,
// found by marching squares with linear interpolation along the grid edges (sub-sample accurate)
// and saddles resolved by the cell-centre average. The tool rides the contour at height z, so it
// finishes steep walls that rasters leave ragged.
//
// The CL map is computed on the field padded by the cutter's reach (open air: nothing there;
// stock top: uncut stock at z = 0), so every contour closes. Levels run from the stock top down to
// the deepest CL over the field itself (not the padding: in open air that is empty space).
//
// No gouge, exactly: linear interpolation along a grid edge is not the CL between samples (next to
// a wall, the field's edge in open air, or the stock edge in stock-top mode the CL jumps by
// millimetres within one pitch), and a chord between two contour points can cut a convex wall.
// So every vertex the tool would cut at slides along its grid edge to the exact contour, every
// segment is verified by the exact swept test of gouge_check.h (GougeChecker::gouge_mm, the dry
// run's kernel) and one that fails gets a midpoint lifted by at most tolerance/4 (a convex wall),
// or is split at a midpoint moved to the free side (a wall's corner, a cliff's rim) or, failing
// that, bridged (lifted by exactly its gouge). Every feed move of the operation — loops, stay-down
// links, plunges — is gouge-free to within float rounding (3e-7 mm). Loop points also stay clear
// for the tool dilated by min(1 um, 0.5 % of the pitch), so that G-code rounding beside a cliff or
// a near-vertical wall does not cut (it moves a point by 0.5 um at 3 decimals).

#include <functional>
#include <vector>

#include "basso/base/cancel.h"
#include "basso/cam/cl/cl_map.h"
#include "basso/cam/strategy/milling.h"
#include "basso/cam/toolpath.h"
#include "basso/core/heightfield.h"

namespace basso::cam {

// One closed loop at constant z: points.front() == points.back().
using ContourLoop = std::vector<Point3>;

// Closed iso-contours of `cl` at height z. Outside the map counts as `outside_mm` (a value below z
// closes loops around regions touching the border). Loops run with the region CL > z on their
// left (counter-clockwise around islands) and never cross themselves or each other.
std::vector<ContourLoop> iso_contours(const Heightfield& cl, double z, double outside_mm);

struct WaterlineOptions {
  double stepdown_mm = 0.5;                // distance between levels, mm (> 0)
  CutDirection cut = CutDirection::climb;  // climb or conventional (zigzag is taken as climb)
  double tolerance_mm = 0.01;              // chord tolerance of the loop simplification, mm (>= 0)
  double stock_to_leave_mm = 0.0;          // allowance, mm (>= 0)
  BorderMode border = BorderMode::open_air;
  double safe_z_mm = 5.0;                // retract height above the stock top, mm (> 0)
  double max_stay_down_mm = 0.0;         // longest link at depth, mm; 0 = the tool diameter
  int threads = 0;                       // CL worker threads (0 = all)
  std::function<void(double)> progress;  // fraction done (0..1), may be empty
  // Contour-parallel clearing: at each level also cut offset loops inside the free part of the
  // relief ({CL <= z}), at distances stepover, 2 stepover, ... from its boundary (the CL contour
  // and the relief's edge), from an exact Euclidean distance transform. Default off.
  bool clear_levels = false;
  double stepover_mm = 0.0;  // clearing loop spacing, mm; 0 = the tool's default
  // Polled by the CL map and per level and loop; once cancelled the strategy returns
  // ErrorCode::cancelled. Default: a token nobody cancels.
  CancelToken cancel;
};

// The clearing loops of one level (see WaterlineOptions::clear_levels) on a CL map whose samples
// [r0, r0 + rows) x [c0, c0 + cols) are the relief: closed loops at height z, each checked
// against the CL at every grid line it crosses (loops that would not pass are left out). This is
// the CL-map model (roughing uses it); waterline_finish checks its offset loops exactly instead.
std::vector<ContourLoop> clearing_loops(const Heightfield& cl, int r0, int c0, int rows, int cols,
                                        double z, double stepover_mm);

// The CL map of `field` padded by the cutter's reach on every side (see above); its origin is
// shifted so coordinates stay the field's.
Result<Heightfield> padded_cl_map(const Heightfield& field, const Tool& tool,
                                  const ClMapOptions& options);

// The loops of one level, in cutting direction (climb or conventional), closed; each loop point is
// at z except where a repair lifted it.
struct WaterlineLevel {
  double z_mm = 0.0;
  std::vector<ContourLoop> loops;
};

// The gouge-free loops of every level, from the top (the contours, then the clearing loops).
// Errors as waterline_finish.
Result<std::vector<WaterlineLevel>> waterline_levels(const Heightfield& field, const Tool& tool,
                                                     const WaterlineOptions& options = {});

// Ordered and linked waterline_levels (stay-down links only where the exact swept test passes).
Result<Operation> waterline_finish(const Heightfield& field, const Tool& tool,
                                   const WaterlineOptions& options = {});

}  // namespace basso::cam
