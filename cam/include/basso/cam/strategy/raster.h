#pragma once
// Raster finishing: parallel passes that follow the CL surface at the heightfield pitch, along X
// (one pass per selected row), along Y (per selected column) or both (cross-hatch: X then Y).
// Passes are spaced `stepover` apart (every k-th row, k = floor(stepover / pitch) >= 1, plus the
// last row so the far edge is covered), simplified within the chord tolerance without ever going
// below the CL (path_simplify.h), refitted with arcs in the pass plane (options.arcs), ordered
// nearest-neighbour and linked (linking.h).

#include <functional>

#include "basso/cam/cl/cl_map.h"
#include "basso/cam/strategy/milling.h"
#include "basso/cam/toolpath.h"
#include "basso/core/heightfield.h"

namespace basso::cam {

enum class RasterAxis { x, y, xy };
std::string_view to_string(RasterAxis axis);

struct RasterOptions {
  RasterAxis axis = RasterAxis::x;  // pass direction
  CutDirection cut = CutDirection::zigzag;
  // Distance between passes, mm. 0 = from scallop_height_mm when that is > 0, else the tool's
  // default stepover. Range: > 0 and <= the tool diameter when given.
  double stepover_mm = 0.0;
  double scallop_height_mm = 0.0;  // target scallop height, mm (>= 0, 0 = unused)
  double tolerance_mm = 0.01;      // chord tolerance of the simplification, mm (>= 0)
  double stock_to_leave_mm = 0.0;  // finishing allowance, mm (>= 0)
  BorderMode border = BorderMode::open_air;
  // stock (default): passes cross the whole field; relief: passes are cut into runs where the
  // cutter reaches the mask's part (gaps under one tool diameter are cut through).
  MachiningBoundary boundary = MachiningBoundary::stock;
  double safe_z_mm = 5.0;         // retract height above the stock top, mm (> 0)
  double max_stay_down_mm = 0.0;  // longest link at depth, mm; 0 = 2 x stepover
  // Arcs in the pass plane (G2/G3 in G18 for X passes, G19 for Y passes) where they stay within
  // the tolerance band and pass the exact swept gouge check, longer lines elsewhere. Default on;
  // not used when corner_split_rad > 0 (split corners take the machine time, arcs the bytes).
  bool arcs = true;
  // How far inside a programmed arc the controller's chords may run (GRBL's arc_tolerance, $12):
  // the gouge check covers every such execution. mm, >= 0, default 0.002 (GRBL's default).
  double arc_chord_allowance_mm = 0.002;
  // Least number of simplified segments one arc replaces (an arc line costs about two lines'
  // bytes). >= 2, default 3.
  int arc_min_segments = 3;
  // Corners between two straight pass segments that turn more than this are split in two, rad:
  // the vertex is replaced by a short chamfer (two corners of half the turn, each taken twice as
  // fast by a GRBL-style planner: less machine time, about one line more per corner), where the
  // chamfer stays in the band and passes the exact gouge check (strategy/pass_corners.h); a
  // second round splits what still turns more than twice this. Turns the arc refit off.
  // 0 = off (default); >= 0 and < pi. 0.15 suits GRBL's default $11 = 0.01 mm.
  double corner_split_rad = 0.0;
  int threads = 0;                       // CL worker threads, 0 = all hardware threads
  std::function<void(double)> progress;  // called with the fraction done (0..1), may be empty
  // Polled before each pass's CL row: once cancelled, raster_finish returns ErrorCode::cancelled.
  // Default: a token nobody cancels.
  CancelToken cancel;
};

// Stepover (mm) that leaves scallops of height h_mm between passes on a flat floor:
// ball (and tapered ball within its ball tip) s = 2 sqrt(2 R h - h^2); bull: that with the corner
// radius plus the flat diameter; V-bit s = 2 h tan(theta / 2); flat: the diameter (no scallop).
double stepover_for_scallop_mm(const Tool& tool, double h_mm);

// The stepover the options resolve to for `tool` (mm).
double resolved_stepover_mm(const Tool& tool, const RasterOptions& options);

// One finishing operation. Errors: invalid_argument for bad options or field (from the CL map),
// cancelled when options.cancel was cancelled.
Result<Operation> raster_finish(const Heightfield& field, const Tool& tool,
                                const RasterOptions& options = {});

}  // namespace basso::cam
