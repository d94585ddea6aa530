#pragma once
// Cutter-location (CL) maps — the exact drop-cutter on a sampled heightfield.
//
//   CL(p) = max over samples q with |q - p| <= R of [ f(q) - h(|q - p|) ]
//
// the lowest tip height at p at which the cutter (radial profile h = Tool::profile, radius R)
// touches but does not cut below the heightfield f. Exact with respect to the sampled field, for
// every tool shape: the samples are the surface, nothing is interpolated between them.
//
// Precisely, with pitch a and p, q lattice points (row, col):
//  - reach: q takes part iff a * sqrt(dx^2 + dy^2) <= R + 1e-9 mm (the 1e-9 keeps lattice points
//    that lie exactly on the rim, e.g. R = 3 mm at a = 0.05 mm is 60 samples, inside);
//  - the profile is evaluated in double at d = min(a * sqrt(dx^2 + dy^2), R); heights are float,
//    so a CL value carries float rounding (about 1e-6 mm for |z| < 10 mm);
//  - masked-out samples (Heightfield::mask == 0) are surface like any other, at their height;
//  - borders (ClMapOptions::border): the field is extended to every lattice point outside it,
//      stock_top: outside samples have f = 0 (the stock top), so CL(p) >= 0 - h(d) where d is the
//                 distance from p to the nearest lattice point outside the field;
//      open_air:  outside samples do not exist (f = -infinity); CL(p) >= f(p) always.
//
// Stock to leave s >= 0 (the offset surface, so roughing leaves an even skin of s): the cutter is
// replaced by its Minkowski sum with a ball of radius s — every point of it stays at least s away
// from every sample — and the CL reported is still that of the REAL tool's tip:
//
//   CL_s(p) = max over |q - p| <= R + s of [ f(q) + s - h_s(|q - p|) ]
//   h_s(r)  = s + min over rho in [max(0, r - s), min(R, r + s)] of [ h(rho) - sqrt(s^2 - (r -
//   rho)^2) ]
//
// h_s is the profile of the offset cutter measured from its own lowest point (h_s(0) = 0 for every
// shape here: their profiles are convex with h(0) = 0), whose tip sits s below the real tip, so
// over a flat surface the real tip sits s above it. Examples: ball R -> ball R + s; flat R -> bull
// (R + s, corner s); bull (R, rc) -> bull (R + s, rc + s); V-bit -> V-bit with its tip and top
// rounded by s. The reach test above uses R + s.
//
// Method (docs/architecture.md, "CL maps"): the disc is split into chords per row offset, each
// evaluated 16 outputs at a time with SIMD and pruned by exact upper bounds (sliding maxima of the
// field minus the least profile value), so the result is the brute-force maximum.

#include <span>
#include <vector>

#include "basso/base/cancel.h"
#include "basso/base/error.h"
#include "basso/cam/tool.h"
#include "basso/core/heightfield.h"

namespace basso::cam {

enum class BorderMode {
  stock_top,  // outside the heightfield the material is at the stock top (z = 0)
  open_air,   // outside the heightfield there is nothing to touch
};

struct ClMapOptions {
  BorderMode border = BorderMode::open_air;  // what lies beyond the field's edges
  double stock_to_leave_mm = 0.0;  // offset surface: the cutter is enlarged by this (>= 0)
  int threads = 0;                 // worker threads; 0 = all hardware threads (>= 0)
  bool simd =
      true;  // AVX-512 or AVX2 where the CPU has it; false = the portable path (same results)
  // Polled per chunk of 8 rows of a full map and before each single row: once cancelled, the
  // functions below return ErrorCode::cancelled. Default: a token nobody cancels.
  CancelToken cancel;
};

// The full CL map: same grid (rows, cols, pitch, origin, mask) as `field`, CL at every sample.
// Errors (invalid_argument): invalid tool (see validate(Tool)), empty field, heights.size() !=
// rows * cols, pitch not > 0, non-finite heights, stock_to_leave_mm < 0 or NaN, threads < 0.
// too_large: the tool (plus stock to leave) spans more than 1024 samples of radius. cancelled:
// options.cancel was cancelled.
Result<Heightfield> cutter_location_map(const Heightfield& field, const Tool& tool,
                                        const ClMapOptions& options = {});

// CL along one row of samples only (for rasters that do not need the full map): out[c] for c in
// [0, cols). Same contract and errors as the full map (heights are checked for finiteness only in
// the rows within reach); row outside [0, rows) is invalid_argument. Uses one thread and pads only
// the 2R + 1 rows it needs; callers parallelise over rows. Per row it costs about 2.3x a full map's
// row (3 mm ball at 0.1 mm, docs/performance.md): below ~40 % of the rows it is the cheaper way.
Result<std::vector<float>> cutter_location_row(const Heightfield& field, const Tool& tool, int row,
                                               const ClMapOptions& options = {});

// CL along several rows (out[i] for rows[i], each cols values, equal bit for bit to
// cutter_location_row(field, tool, rows[i], options)): rows that lie close together share one
// padded band of the field (rows[i] within 64 of the band's first row, in the given order), so a
// raster whose passes are nearer than 2R + 1 rows pads each field row about once instead of once
// per pass. Bands run on options.threads workers (0 = all). Same errors as cutter_location_row
// (the first bad row in `rows` order is reported).
Result<std::vector<std::vector<float>>> cutter_location_rows(const Heightfield& field,
                                                             const Tool& tool,
                                                             std::span<const int> rows,
                                                             const ClMapOptions& options = {});

// h_s(r) above: the profile of `tool` offset by stock_to_leave_mm (= Tool::profile when it is 0),
// for 0 <= r_mm <= radius + stock_to_leave_mm (r is clamped to that range). The tool must be valid.
double offset_profile(const Tool& tool, double stock_to_leave_mm, double r_mm);

}  // namespace basso::cam
