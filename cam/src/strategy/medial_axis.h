#pragma once
// Private: the interior medial axis of a closed outline from Boost.Polygon's segment Voronoi
// diagram (Boost 1.74, header-only), as polylines whose points carry their exact clearance — the
// distance to the nearest outline point, i.e. the radius of the largest empty disc there.

#include <vector>

#include "basso/base/error.h"
#include "vcarve_geometry.h"

namespace basso::cam::detail {

struct MedialPoint {
  double x = 0.0, y = 0.0;
  double clearance = 0.0;  // distance to the outline, mm
};
using MedialChain = std::vector<MedialPoint>;

// The medial axis of the region left of every segment (oriented_segments). Voronoi edges between
// a segment and its own end point (Boost's secondary edges) are not part of it; curved
// (point–segment) and point–point edges are sampled so that linear interpolation of the clearance
// between samples is within tolerance_mm; segment–segment edges are exact with their two ends.
// Chains join edges through vertices where exactly two medial edges meet. Coordinates are
// quantised to a grid of at most 0.1 µm for the diagram (Boost's integer input); the
// clearances are computed on the quantised outline. Errors: too_large when the outline spans
// more than 200 m.
Result<std::vector<MedialChain>> medial_axis(const std::vector<Segment2>& segments,
                                             double tolerance_mm);

}  // namespace basso::cam::detail
