#pragma once
// Links between cutting sections: order the sections to cut rapid travel, then join them with
// a feed move at depth (when the straight link is short and gouge-free), a lifted link (up, across
// and down, each part gouge-free, when the straight one is not), or a retract to the safe height,
// a rapid, and a plunge at plunge feed.

#include <functional>
#include <vector>

#include "basso/cam/toolpath.h"

namespace basso::cam {

// The shape of one segment of a section: straight, or an arc (in `plane`, around `center`) that
// ends at the segment's second point.
struct SectionArc {
  MoveKind kind = MoveKind::feed;  // feed (straight), arc_cw or arc_ccw
  Point3 center;                   // arcs: absolute centre
  Plane plane = Plane::xy;         // arcs
};

// One continuous cut: the tool feeds through `points` in order.
struct Section {
  std::vector<Point3> points;
  bool reversible = true;  // may be cut end to start (zig-zag rasters); false for one-way cuts
  bool closed = false;     // a loop (first == last point): may start at any of its points
  int ramp_segments = 0;   // the first n segments are an entry ramp, cut at plunge feed
  // Height (mm) at or above which the tool footprint at the section's start is known to be free of
  // material: the rapid down stops `LinkOptions::approach_clearance_mm` above it and the rest is a
  // plunge. 0 = the stock top.
  double clear_z_mm = 0.0;
  // Empty (every segment straight) or one per segment: arcs[k] shapes points[k] -> points[k + 1].
  std::vector<SectionArc> arcs;
  // Empty (none) or one per point: points[k] is written at 0.1 um (Move::fine) when fine[k].
  std::vector<bool> fine;
};

// The section cut end to start: points and segments reversed, arcs turning the other way.
void reverse_section(Section& s);

// Is the straight move a→b at or above the CL everywhere it passes? (strategy-specific)
using LinkCheck = std::function<bool(const Point3& a, const Point3& b)>;

// The longest lifted link (XY, mm) waterline and roughing try before a retract to safe Z (or two
// tool diameters, when longer). A lifted link runs at feed, a retract climbs to safe Z and back
// at the rapid rate and plunges the last approach_clearance_mm: on a hobby router (5000 mm/min XY
// and 1500 mm/min Z rapids, config/machines/hobby-router.json) the lifted link at 1200-1500 mm/min
// is the faster one up to about 20 mm; on GRBL's defaults (500 mm/min on every axis, feeds
// clamped to it) it always is. Measured on photographs (docs/performance.md, Session 9): 20 mm
// gave less planned time than 6 mm on both profiles, 40 mm no less on the router.
inline constexpr double kLiftedLinkReachMm = 20.0;

struct LinkOptions {
  double safe_z_mm = 5.0;              // retract height, mm above the stock top (> 0)
  double approach_clearance_mm = 1.0;  // rapid down to this above clear_z, then plunge (>= 0)
  double max_stay_down_mm = 0.0;       // longest link cut at depth; 0 = never stay down (>= 0)
  double feed_mm_per_min = 1500.0;     // cutting feed (> 0)
  double plunge_mm_per_min = 500.0;    // plunge and ramp feed (> 0)
  // When the straight link fails the check: try a lifted one (up at feed to the least height z
  // below safe Z - approach_clearance at which the level move passes, across, down at plunge
  // feed; each part checked) before retracting to safe Z. Default true.
  bool lift_links = true;
  // Longest lifted link (XY, mm): 0 = max_stay_down_mm. >= 0.
  double max_lifted_link_mm = 0.0;
  // Workers that test the links (each link's choice depends only on its two ends, so the moves
  // are the same for any count): 1 = the calling thread (default); 0 = the current executor's
  // (base/parallel.h), > 1 at most that many. Above 1 the check must be safe to call concurrently.
  int check_threads = 1;
};

// Greedy nearest-neighbour order starting from `start` (XY distance): each next section is the
// unvisited one whose start — or end when reversible, or any point when closed — is nearest;
// sections are reversed or rotated in place accordingly.
void order_sections(std::vector<Section>& sections, const Point3& start);

// Moves for the sections in the given order, starting from an unknown position (first move: rapid
// to safe Z) and ending retracted at safe Z. `check` may be empty (never stay down). The links are
// decided first (on options.check_threads workers), then the moves written in order.
std::vector<Move> link_sections(const std::vector<Section>& sections, const LinkOptions& options,
                                const LinkCheck& check);

}  // namespace basso::cam
