#pragma once
// Path simplification that never cuts below the cutter-location surface.
//
// A pass samples the CL at every heightfield sample it crosses: (s_k, z_k) with s the distance
// along the pass and z_k the CL there. The simplified pass keeps a subset of the samples (always
// the first and last) such that every straight segment between kept samples i < j satisfies, at
// every sample k in between,
//     z_k <= z_line(s_k) <= z_k + tolerance
// i.e. the tool never goes below the CL at a sample it passes, and never more than the chord
// tolerance above it. The greedy choice (extend each segment as far as the slope window allows)
// is O(n) amortised: the constraints of the samples crossed bound the segment's slope to an
// interval; a sample can end the segment when its own slope lies in that interval.

#include <span>
#include <vector>

namespace basso::cam {

// Indices into s/z of the kept samples, increasing, first and last included. s must be strictly
// increasing; tolerance_mm >= 0 (0 keeps only exactly collinear runs).
std::vector<int> simplify_above_floor(std::span<const double> s, std::span<const double> z,
                                      double tolerance_mm);

// Simplification within the band [z_k, z_k + tolerance]: like simplify_above_floor, but the kept
// vertices may themselves sit anywhere in their sample's band (not only on the CL), so convex
// stretches (hills, where every chord between CL samples dips below the CL) are bridged by
// lifted chords too. Greedy with the whole feasible set: a segment from vertex a is described by
// its height u at a and its slope m; the samples it crosses cut the (u, m) plane down to a convex
// polygon (two half-planes per sample), and the segment runs to the farthest sample for which that
// polygon is not empty. Its end may then lie anywhere in the polygon's range of heights there,
// which is where the next segment starts. The heights are chosen last, from the end back, each
// line in the middle of the slopes its polygon allows. On a parabola this is within one segment
// of the least number for lines in the band (tests/cam/simplify_test.cpp). Every vertex's height
// lies in its band; O(n * polygon size).
struct BandVertex {
  int index = 0;   // sample index
  double z = 0.0;  // height of the polyline there, in [z[index], z[index] + tolerance]
};
std::vector<BandVertex> simplify_in_band(std::span<const double> s, std::span<const double> z,
                                         double tolerance_mm);

}  // namespace basso::cam
