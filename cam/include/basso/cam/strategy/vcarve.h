#pragma once
// V-carving: a closed outline cut with a V-bit so that the walls rise from a centreline to the
// outline at the bit's own flank angle — the sign-maker's carved lettering (Vectric VCarve,
// F-Engrave). The exact carved surface for a sharp V-bit of included angle θ is
//     z*(p) = −min(d(p), r_max) / tan(θ/2)      inside the outline, 0 outside,
// d the distance from p to the outline and r_max the widest half-width the bit may cut: its
// radius, or less when a maximum depth is set (r_max = max_depth·tan(θ/2)). Where d > r_max the
// floor is flat at −r_max/tan(θ/2) and is cleared with a flat end mill (the clearing tool).
//
// Two methods produce the V-bit's moves (docs/vcarve.md):
//  - raster: the target z* on a grid (exact distance to the outline's segments at every sample)
//    finished with raster passes one pitch apart — the CL map makes it gouge-free by construction;
//  - vector: the outline's medial axis (Boost.Polygon's segment Voronoi diagram), one centreline
//    pass with the tip at −min(clearance, r_max)/tan(θ/2), plus the loop at d = r_max when the
//    floor exists. Far fewer moves, and the walls come out as sharp as the bit.
// The straight skeleton is not the V-carve skeleton (it cuts too deep at reflex corners): the
// medial axis keeps the true Euclidean clearance.

#include <optional>
#include <vector>

#include "basso/base/cancel.h"
#include "basso/cam/toolpath.h"
#include "basso/core/heightfield.h"

namespace basso::cam {

struct Point2 {
  double x = 0.0, y = 0.0;
  friend bool operator==(const Point2&, const Point2&) = default;
};

// Closed outlines in mm: each loop's last point joins its first (no repeated point). Loops may
// nest (letters with counters: the inside is where an odd number of loops encloses the point)
// but must not cross themselves or each other.
struct Outline {
  std::vector<std::vector<Point2>> loops;
  friend bool operator==(const Outline&, const Outline&) = default;
};

// The outline of a mask: the boundary of its part (mask 1), traced by marching squares half way
// between part and background samples. Errors: invalid_argument when the field has no mask or no
// part sample.
Result<Outline> outline_of_mask(const Heightfield& field);

// Closed outlines from polylines (a line drawing's strokes): each must end where it starts
// (within `join_mm`). An open one is an invalid_argument error naming its index and gap.
Result<Outline> outline_from_polylines(const std::vector<std::vector<Point2>>& polylines,
                                       double join_mm = 1e-6);

// Checks an outline for V-carving: at least one loop, every loop with >= 3 distinct points and a
// non-zero area, finite coordinates, no two segments crossing. The error names the loop and point.
Result<void> check_outline(const Outline& outline);

enum class VcarveMethod { vector, raster };

struct VcarveOptions {
  VcarveMethod method = VcarveMethod::vector;
  // Deepest cut, mm (>= 0); 0 = as deep as the V-bit's cone allows (r_max = its radius).
  double max_depth_mm = 0.0;
  // Flat end mill that clears the floor (d > r_max) before the V-bit; required by the vector
  // method when the outline is wider than 2 r_max, optional for raster (the V-bit's passes then
  // clear the floor themselves).
  std::optional<Tool> clearing_tool;
  double pitch_mm = 0.1;       // raster target grid spacing, mm (> 0); also the raster stepover
  double tolerance_mm = 0.01;  // chord tolerance along curved medial edges, mm (> 0)
  double safe_z_mm = 5.0;      // retract height above the stock top, mm (> 0)
  // Polled between stages and per raster pass; once cancelled vcarve returns ErrorCode::cancelled.
  CancelToken cancel;
};

// r_max for the tool and options, mm: the V-bit radius, or max_depth·tan(θ/2) when smaller.
double vcarve_max_half_width_mm(const Tool& vbit, const VcarveOptions& options);

// The target z* on a grid of `pitch_mm` covering the outline's bounding box plus one pitch on
// every side, origin at the lower-left sample; mask = inside the outline. Distances are exact to
// the outline's segments (a nearest-segment transform seeded next to the outline).
Result<Heightfield> vcarve_target(const Outline& outline, const Tool& vbit,
                                  const VcarveOptions& options = {});

// The operations that carve the outline: [clearing with the flat end mill,] the V-bit pass.
// Errors: invalid_argument for a bad outline (check_outline), a tool that is not a sharp V-bit, a
// clearing tool that is not flat, bad options, a floor without a clearing tool (vector method);
// cancelled.
Result<std::vector<Operation>> vcarve(const Outline& outline, const Tool& vbit,
                                      const VcarveOptions& options = {});

}  // namespace basso::cam
