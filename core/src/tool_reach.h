#pragma once
// Private: what a ball-nose cutter can carve of a heightfield. The surface a tool leaves is the
// morphological closing of the target by the tool's shape (dilation: the lowest tool tip that
// does not gouge; erosion: the lowest surface those tips leave). For a ball of radius R the
// closing is taken with the paraboloid q(u) = |u|²/(2R): it osculates the ball at its tip, its
// solid contains every position of the ball and shaft touching it (its curvature is at most 1/R,
// Blaschke's rolling theorem), so a surface closed by q is carved by the ball exactly. The
// paraboloid is separable, so each closing is four passes of the lower-envelope distance
// transform (Felzenszwalb & Huttenlocher, "Distance transforms of sampled functions", Theory of
// Computing 8, 2012, Algorithm 1) — O(samples), whatever the radius.

namespace basso::detail {

// z (rows × cols, mm, sample spacing pitch_mm) replaced by its closing with the paraboloid of
// radius radius_mm. Work split over `workers` threads.
void close_by_ball(float* z, int rows, int cols, double pitch_mm, double radius_mm, int workers);

}  // namespace basso::detail
