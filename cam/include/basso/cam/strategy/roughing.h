#pragma once
// Z-level roughing: step-down levels from the stock top (z = 0) to the deepest CL of the roughing
// tool enlarged by the stock to leave. At each level z the tool may stand wherever
// CL_leave(p) <= z; everywhere there the material above z is still uncut (every earlier level
// cleared only down to its own height), so the level is a constant-Z raster over exactly that
// region (one pass per interval of each selected row) or, with offset_loops, its boundary
// contour and the offset loops inside it. Entries plunge (or ramp) at plunge feed
// from just above the previous level, which the same pass position cleared. Links (linking.h)
// stay down when short, else lift over the gap (up to kLiftedLinkReachMm or two diameters), else
// retract, each decided by the exact swept test (gouge_check.h) against the relief plus the stock
// to leave: a link clear of it cuts at most one stepdown of material, as a pass does.

#include <functional>

#include "basso/cam/cl/cl_map.h"
#include "basso/cam/strategy/milling.h"
#include "basso/cam/toolpath.h"
#include "basso/core/heightfield.h"

namespace basso::cam {

enum class RoughEntry { plunge, ramp };

struct RoughingOptions {
  double stepdown_mm = 1.0;        // depth per level, mm (> 0)
  double stepover_mm = 0.0;        // distance between passes, mm; 0 = the tool's default
  double stock_to_leave_mm = 0.3;  // skin left for finishing, mm (>= 0)
  CutDirection cut = CutDirection::zigzag;
  bool along_y = false;  // passes along Y instead of X
  // Clear each level with offset loops (the level's contour, then loops stepover, 2 stepover, ...
  // inside it, see waterline.h clearing_loops) instead of constant-Z rasters. Needs
  // stepover > pitch. Loops are entered by plunging.
  bool offset_loops = false;
  RoughEntry entry = RoughEntry::plunge;
  double ramp_angle_deg = 3.0;  // ramp entries: descent angle, degrees (0 < a <= 45)
  BorderMode border = BorderMode::open_air;
  double safe_z_mm = 5.0;                // retract height above the stock top, mm (> 0)
  double max_stay_down_mm = 0.0;         // longest link at depth, mm; 0 = 2 x stepover
  int threads = 0;                       // CL worker threads (0 = all)
  std::function<void(double)> progress;  // fraction done (0..1), may be empty
  // Polled by the CL map and once per level: once cancelled, rough_z_level returns
  // ErrorCode::cancelled. Default: a token nobody cancels.
  CancelToken cancel;
};

// The level heights, top down: -stepdown, -2 stepdown, ... and finally the deepest CL (with the
// stock to leave) itself. Empty when nothing lies below the stock top.
std::vector<double> roughing_levels(double deepest_cl_mm, double stepdown_mm);

// Errors: invalid_argument for bad options or tool; the CL map's errors; cancelled.
Result<Operation> rough_z_level(const Heightfield& field, const Tool& tool,
                                const RoughingOptions& options = {});

}  // namespace basso::cam
