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
// sampled at angle steps (chord sagitta s <= 0.2 um on valley arcs, <= 1 um on hill arcs) and
// lowered by
//     delta = 1.1 (e + s) / cos(alpha_max)
// (s only on valley arcs, whose chords lie above the arc; a hill arc's chords lie below it, so
// coarser ones only make the check stricter; the factor covers the radial-to-vertical
// conversion). L lies below M at every x over the same x range, and raising positions only raises
// the swept envelope, so swept(M) >= swept(L) >= f wherever every segment of L is gouge-free:
// at or above the pass's verified polyline over its x range (the same monotonicity; compared at
// the union of both vertex sets), else by GougeChecker::gouge_mm(L_k, L_k+1) == 0 (PassCheck: the
// lattice proof, then the scan). Straight replacements are checked as they are cut (between clear
// ends: their ends are pass vertices).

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
