#pragma once
// Private: gouge checks of straight segments against a CL map.

#include "basso/cam/toolpath.h"
#include "basso/core/heightfield.h"

namespace basso::cam::detail {

// True when the segment a→b is at or above the CL wherever it crosses a grid line: at each
// crossing the CL is interpolated linearly between the two samples of that grid line (the same
// model marching squares uses), and at grid samples it passes it is the sample. `eps` slack.
bool segment_clear_of_cl(const Heightfield& cl, const Point3& a, const Point3& b,
                         double eps = 1e-9);

// Conservative: true when the segment a→b is at or above the highest of the four CL samples of
// every cell it passes (sampled at quarter-pitch steps). Implies segment_clear_of_cl.
bool segment_clear_conservative(const Heightfield& cl, const Point3& a, const Point3& b);

}  // namespace basso::cam::detail
