#pragma once
// Private to basso_cam: the free-minimum proof of GougeChecker::scan_ball_x (gouge_scan_ball_x.cpp)
// over a range of columns, four columns per step with AVX2 (runtime dispatch, portable fallback).
//
// For a ball of radius R moving along X with slope m, a sample at along t (the move's height
// there z(t) = z0 + m t, extended linearly) and across p, rho = sqrt(R^2 - p^2), is swept no lower
// than z(t) + R - k rho, k = sqrt(1 + m^2) (the minimum over every w of z(t + w) + R -
// sqrt(rho^2 - w^2)), with equality when the minimiser t + w*, w* = -m rho / k, lies on the move.
// The test here: for every row j and column c with t_c in [t_lo[j], t_hi[j]] (every column when
// t_lo is null),
//     f(j, c) + k rho_j <= z(t_c) + lift,   lift = R - s - spare.

namespace basso::cam::detail {

struct FreeBoundColumns {
  const float* const* rows = nullptr;  // the rows within reach, each indexed by column
  const double* k_rho = nullptr;       // k * rho_j per row
  const double* t_lo = nullptr;        // per row, the along range tested (null: all columns)
  const double* t_hi = nullptr;
  int n_rows = 0;
  double origin_x = 0, pitch = 1;  // x of column c = origin_x + c * pitch
  double x0 = 0, ux = 1;           // t_c = (x_c - x0) * ux
  double z0 = 0, slope = 0;        // z(t) = z0 + slope * t
  double lift = 0;                 // the right side is z(t_c) + lift
};

// A tested sample that fails the inequality (or is NaN): column, and row index into rows.
struct FreeBoundMiss {
  int col = -1, row = -1;
};

// The first column of c0..c1 (in order) holding a tested sample that fails, and such a sample in
// it; col = -1 when every tested sample holds.
FreeBoundMiss free_bound_miss(const FreeBoundColumns& b, int c0, int c1);

// The same, one sample at a time.
FreeBoundMiss free_bound_miss_scalar(const FreeBoundColumns& b, int c0, int c1);

}  // namespace basso::cam::detail
