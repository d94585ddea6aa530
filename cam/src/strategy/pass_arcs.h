#pragma once
// Private to basso_cam: arcs in the pass plane. A raster pass lies in a vertical plane (XZ for X
// passes); its verified polyline (make_pass) is refitted with circular arcs and longer lines where
// they stay in the tolerance band and pass the exact swept gouge check.
//
// Exactness of an arc (docs/simulation.md, "Arcs in the pass plane"). A controller does not cut
// the ideal arc: GRBL cuts chords whose vertices lie on it (deviation <= its arc_tolerance, $12),
// the written centre and end points are rounded to 1 um, and the radii at the two ends then
// differ by dr. GRBL's mc_arc rounds its segment count down, so a short arc's chords deviate up
// to 4 x $12: the allowance of an arc is the larger of $12 and GRBL's chord deviation for it.
// Every such execution M stays within e = allowance + dr + 1.5 um of the ideal arc
// (radially; on a valley arc GRBL's chords lie inside the circle, above the arc, so only
// dr + 1 um there). The arc is a graph z(x) over the pass with tangents at most 70 degrees from
// level, so M stays above z(x) - e / cos(alpha) at every x. The check polyline L is the arc
// sampled at angle steps (chord sagitta s <= 0.2 um) and lowered by
//     delta = 1.1 (e + s) / cos(alpha_max)
// (s only on valley arcs, whose chords lie above the arc; the factor covers the radial-to-
// vertical conversion). L lies below M at every x over the same x range, and raising positions
// only raises the swept envelope, so swept(M) >= swept(L) >= f wherever
// GougeChecker::gouge_mm(L_k, L_k+1) == 0 for every segment of L (PassCheck: the lattice proof,
// then the scan). Straight replacements are checked as they are cut (between clear ends: their
// ends are pass vertices).
//
// Ends on the grid (PassArcOptions::ends_on_grid). When every pass vertex already lies on the 1 um
// grid (x on it, z rounded up to it, as the writer would round it: make_pass does this on fields
// whose samples lie on the grid), both dialects write the ends and the grid centre exactly, so
// only dr and float slack (0.1 um) separate M from the ideal arc: e = allowance + dr + 0.1 um, and
// the controllers' radius checks (GRBL: |r0 - r1| <= 5 um; LinuxCNC: <= 0.1 % of r) see dr
// itself. Arcs of small radius then pass LinuxCNC's check, which 1 um of end rounding fails below
// r = 1.5 mm; on photographs this turns 5-6 x more of a pass into arcs.

#include <span>
#include <vector>

#include "basso/cam/toolpath.h"
#include "basso/core/heightfield.h"
#include "strategy/pass_check.h"

namespace basso::cam::detail {

struct PassArcOptions {
  double tolerance_mm = 0.01;  // band top: an arc stays at or below CL + tolerance at every sample
  double lift_mm = 0.0;        // band floor used by make_pass (CL + lift), mm >= 0
  // How far inside an arc the controller's own chords may run, mm (GRBL's arc_tolerance $12,
  // default 0.002). The check covers every execution within it. >= 0.
  double chord_allowance_mm = 0.002;
  int min_segments = 3;  // an arc replaces at least this many polyline segments (>= 2)
  // Every vertex given to fit_pass_arcs lies on the 1 um grid and is written unrounded (above).
  bool ends_on_grid = false;
};

// One vertex of a fitted pass: the end of a straight segment or of an arc from the previous one.
struct PassVertex {
  Point3 p;
  bool arc = false;
  Point3 center;      // arcs: centre in the pass plane (y = the pass's y), on the 1 um grid
  Point3 mid;         // arcs: the arc's point halfway (fixes its direction in any frame)
  bool fine = false;  // p is on the 0.1 um grid and written there (Move::fine): split corners
};

// The refitted pass. `pts`: the verified polyline of one working-field row (y constant, x not
// decreasing), `cl`: the CL at samples first .. first + cl.size() - 1 of that row. The first and
// last vertices are kept; every returned segment is gouge-free by the exact check above and lies
// at or below CL + tolerance at the samples it spans.
std::vector<PassVertex> fit_pass_arcs(std::span<const Point3> pts, std::span<const float> cl,
                                      int first, const Heightfield& work, const PassCheck& check,
                                      const PassArcOptions& options);

// The arc move from `start` through the vertex's arc in `plane` (xz or yz), its direction chosen
// so that it bulges like the fitted arc (through `through`, a point of the arc's interior).
Move pass_arc_move(const Point3& start, const Point3& end, const Point3& center, Plane plane,
                   const Point3& through, double feed_mm_per_min);

}  // namespace basso::cam::detail
