#pragma once
// Private to basso_cam: the cheap per-sample tests of GougeChecker::scan_ball_x for a ball moving
// along X, on one row block of at most 32 samples at once (gouge_check.h, "A ball moving along X").
//
// A sample c of the block (height f, x = origin_x + c * pitch, along t = (x - x0) * ux) needs the
// exact kernel only when none of these holds:
//  - floor >= f + s: the lowest conceivable swept height over the row, z_low + R - rho;
//  - z_line + slope * t >= f + s: a lower bound linear along the move (gouge_scan_ball_x.cpp);
//  - t <= lo_a or t >= hi_a: outside the clear-ends window.
// The tests are the scan's own expressions, in the same order of operations and without
// contraction into fused multiply-adds, so a sample passes here exactly when it passes there; the
// AVX2 version evaluates four samples per instruction (runtime dispatch, portable fallback).

#include <cstdint>

namespace basso::cam::detail {

struct BallRowFilter {
  double stock = 0;           // stock to leave s, mm
  double floor = 0;           // z_low + R - rho, mm
  double origin_x = 0;        // x of column 0, mm
  double pitch = 1;           // column pitch, mm
  double x0 = 0, ux = 1;      // the move's start x and its X direction (+1 or -1)
  double z_line = 0;          // the bound's height at t = 0, mm
  double slope = 0;           // dz per mm along the move
  double lo_a = 0, hi_a = 0;  // the along window (exclusive)
};

// Bit i set when sample k0 + i (row[k0 + i], 0 <= i < n <= 32) needs the kernel.
std::uint32_t ball_row_candidates(const BallRowFilter& f, const float* row, int k0, int n);

// The same, one sample at a time (the reference the vector version must equal).
std::uint32_t ball_row_candidates_scalar(const BallRowFilter& f, const float* row, int k0, int n);

}  // namespace basso::cam::detail
