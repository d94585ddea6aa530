// GougeChecker::scan for a ball of radius R moving along X (every raster pass move and arc chord
// in its working field): the same kernel on the same samples that can gouge, fewer bounds tested.
//
// Bounds (all exact lower bounds of the swept height at a sample at along t, across p, within
// reach; rho = sqrt(R^2 - p^2); z(t) = z0 + m t, the move's height extended linearly):
//  - the lowest end: z_low + h(|p|) = z_low + R - rho (and h of the distance for samples beyond
//    the move's ends);
//  - the free minimum: min over |w| <= rho of z(t + w) + R - sqrt(rho^2 - w^2)
//    = z(t) + R - sqrt(1 + m^2) rho, which the move's extent can only raise. It is at least the
//    parabola bound of gouge_check.h and the lowest tip within reach, so it replaces both.
// Each is applied with 1e-9 mm to spare, far above the kernel's rounding, so a skipped sample is
// one the kernel finds uncut: the value and the gouging samples are the kernel's. First per tile
// of 4 rows and block of 16 columns (the tile's least |across|), then per row and block, then per
// sample (ball_row_filter.h, four at a time), then the kernel.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>

#include "basso/cam/cl/gouge_check.h"
#include "cl/ball_free_bound.h"
#include "cl/ball_row_filter.h"
#include "simulate/swept_cutter.h"

namespace basso::cam {

namespace {
constexpr double kSpare = 1e-9;  // mm: every bound is required to clear f + s by this much

int floor_div(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// The kernel (height_below's arithmetic for a ball along X): f + s - swept at the sample at along
// t, across p (rho = sqrt(max(0, R^2 - p^2))), fq = f + s, when the sample is within reach and cut;
// else 0.
inline double ball_x_cut(const detail::SegmentSweep& sweep, double t, double p, double rho,
                         double fq) {
  constexpr double eps = 1e-9;
  const double lo = std::max(-t, -rho);
  double hi = std::min(sweep.length - t, rho);
  if (lo > hi + eps) return 0.0;
  hi = std::max(lo, hi);
  const double w = std::clamp(sweep.ball_factor * rho, lo, hi);
  const double r_sq = w * w + p * p;
  const double z = sweep.z0 + sweep.slope * (t + w) + sweep.shape->radius -
                   std::sqrt(std::max(0.0, sweep.shape->radius_sq - r_sq));
  return z < fq ? fq - z : 0.0;
}

// The columns of the field whose along t lies in [|ball_factor| R, length - |ball_factor| R]
// (empty: first > second), where the free minimum is the swept height.
std::pair<int, int> interior_columns(const detail::SegmentSweep& sweep, const Heightfield& f) {
  const double w = std::abs(sweep.ball_factor) * sweep.shape->radius + 1e-9;  // largest |w*|
  const double t_lo = w, t_hi = sweep.length - w;
  if (!(t_lo <= t_hi)) return {0, -1};
  const double xa = sweep.ux > 0 ? sweep.x0 + t_lo : sweep.x0 - t_hi;
  const double xb = sweep.ux > 0 ? sweep.x0 + t_hi : sweep.x0 - t_lo;
  int c0 = std::max(0, static_cast<int>(std::ceil((xa - f.origin_x_mm) / f.pitch_mm)));
  int c1 = std::min(f.cols - 1, static_cast<int>(std::floor((xb - f.origin_x_mm) / f.pitch_mm)));
  // t is monotone in c: checked at both ends (the divisions round), so every column between holds.
  const auto inside = [&](int c) {
    const double t = (f.x_mm(c) - sweep.x0) * sweep.ux;
    return t >= t_lo && t <= t_hi;
  };
  while (c0 <= c1 && !inside(c0)) ++c0;
  while (c0 <= c1 && !inside(c1)) --c1;
  return {c0, c1};
}
}  // namespace

double GougeChecker::scan_ball_x(const detail::SegmentSweep& sweep, double bx0, double bx1,
                                 const Window& win, std::vector<FieldSample>* gouging) const {
  const Heightfield& f = *field_;
  const detail::CutterShape& shape = *sweep.shape;
  const double R = shape.radius, s = options_.stock_to_leave_mm, m = sweep.slope;
  const bool stock_top = options_.border == BorderMode::stock_top;
  const double tilt = std::sqrt(1.0 + m * m), inv_pitch = 1.0 / f.pitch_mm;
  const auto free_offset = [&](double rho) { return R - tilt * rho; };  // swept >= z(t) + this
  // z(t) at the block's end where it is lowest (z is linear along the move).
  const auto z_lowest = [&](int k0, int k1) {
    const double ta = (f.x_mm(k0) - sweep.x0) * sweep.ux, tb = (f.x_mm(k1) - sweep.x0) * sweep.ux;
    return sweep.z0 + m * (m > 0 ? std::min(ta, tb) : std::max(ta, tb));
  };
  // The first sample of columns c0..c1 within reach (with unclamped_only: whose minimiser lies
  // on the move) that does not clear the free minimum by kSpare (ball_free_bound.h), as (row,
  // column); row = -1 when there is none, -2 when not tried (rows outside the field hold material
  // under stock_top).
  const auto free_bound_miss = [&](int c0, int c1, bool unclamped_only) -> std::pair<int, int> {
    constexpr int kMaxRows = 128;
    if (stock_top && (win.r0 < 0 || win.r1 >= f.rows)) return {-2, 0};
    // Filled up to n before use (no zeroing: this runs for most moves).
    std::array<const float*, kMaxRows> rows;     // NOLINT(cppcoreguidelines-pro-type-member-init)
    std::array<int, kMaxRows> row_of;            // NOLINT(cppcoreguidelines-pro-type-member-init)
    std::array<double, kMaxRows> k_rho, lo, hi;  // NOLINT(cppcoreguidelines-pro-type-member-init)
    const double lift = R - s - kSpare;
    int n = 0;
    const auto add = [&](int r, double rho, double widen) {
      const double w = sweep.ball_factor * rho;
      rows[n] = &f.heights[f.index(r, 0)], row_of[n] = r;
      lo[n] = -w - widen, hi[n] = sweep.length - w + widen;  // t + w* on the move, widened
      k_rho[n++] = tilt * rho;
    };
    const int line = static_cast<int>(std::lround((sweep.y0 - f.origin_y_mm) / f.pitch_mm));
    const int reach = static_cast<int>(ball_rho_.size()) - 1;
    if (f.y_mm(line) == sweep.y0 && reach >= 0 && 2 * reach + 1 <= kMaxRows) {
      // On a lattice row (every pass move): rho from the table, rounded up by 1e-7 (an upper
      // bound of the kernel's, whose across differs from k pitch by rounding), every row the
      // kernel could reach included, the along range widened to match.
      for (int r = std::max(line - reach, 0); r <= std::min(line + reach, f.rows - 1); ++r)
        add(r, ball_rho_[static_cast<std::size_t>(std::abs(r - line))], 1e-6);
    } else {
      for (int r = std::max(win.r0, 0); r <= std::min(win.r1, f.rows - 1); ++r) {
        const double p = (f.y_mm(r) - sweep.y0) * sweep.ux, rho_sq = shape.radius_sq - p * p;
        if (rho_sq < -1e-9) continue;  // out of reach (the kernel's test)
        if (n == kMaxRows) return {-2, 0};
        add(r, std::sqrt(std::max(0.0, rho_sq)), kSpare);
      }
    }
    const auto miss = detail::free_bound_miss({.rows = rows.data(),
                                               .k_rho = k_rho.data(),
                                               .t_lo = unclamped_only ? lo.data() : nullptr,
                                               .t_hi = unclamped_only ? hi.data() : nullptr,
                                               .n_rows = n,
                                               .origin_x = f.origin_x_mm,
                                               .pitch = f.pitch_mm,
                                               .x0 = sweep.x0,
                                               .ux = sweep.ux,
                                               .z0 = sweep.z0,
                                               .slope = m,
                                               .lift = lift},
                                              c0, c1);
    return miss.col < 0 ? std::pair{-1, 0} : std::pair{row_of[miss.row], miss.col};
  };
  // The scan's value at the sample (r, c) of the field, 0 where the scan skips it (outside the
  // window) or it is not cut.
  const auto cut_at = [&](int r, int c) {
    const double t = (f.x_mm(c) - sweep.x0) * sweep.ux;
    if (r < win.r0 || r > win.r1 || c < win.col_lo || c > win.col_hi) return 0.0;
    if (t <= win.lo_a || t >= win.hi_a) return 0.0;
    const double p = (f.y_mm(r) - sweep.y0) * sweep.ux, rho_sq = shape.radius_sq - p * p;
    if (rho_sq < -1e-9) return 0.0;
    return ball_x_cut(sweep, t, p, std::sqrt(std::max(0.0, rho_sq)), f.at(r, c) + s);
  };
  if (win.both_clear && !gouging && win.decide_tol >= 0) {
    // Both ends gouge-free (up to decide_tol): a sample whose minimiser is clamped to an end is
    // swept by the tool standing there, so it is clear; every other sample is swept exactly at
    // the free minimum. So the move is clear when those clear it (0 is on the right side), and it
    // is not when the first that does not is cut deeper than decide_tol (its kernel value: the
    // scan finds it too).
    const double near = std::abs(sweep.ball_factor) * R + 1e-6;  // the largest |w*|, widened
    const int c0 = static_cast<int>(std::floor((bx0 - near - f.origin_x_mm) / f.pitch_mm)) - 1;
    const int c1 = static_cast<int>(std::ceil((bx1 + near - f.origin_x_mm) / f.pitch_mm)) + 1;
    if (!(stock_top && (c0 < 0 || c1 >= f.cols))) {
      const auto [r, c] = free_bound_miss(std::max(c0, 0), std::min(c1, f.cols - 1), true);
      if (r == -1) return 0.0;
      if (r >= 0)
        if (const double cut = cut_at(r, c); cut > win.decide_tol) return cut;
    }
  }
  double worst = 0.0;
  // The scan over columns col_lo..col_hi of the window.
  const auto scan_columns = [&](int col_lo, int col_hi) {
    const int blk_first = floor_div(col_lo, kBlock);
    // The kernel on samples k0..k1 of row r (height_below's arithmetic for a ball along X).
    const auto visit_row = [&](int r, int k0, int k1, double p, double rho, double z_line) {
      const double floor = sweep.z_low + R - rho;
      const auto sample = [&](int c) {
        const bool in = r >= 0 && r < f.rows && c >= 0 && c < f.cols;
        if (!in && !stock_top) return;
        const double fq = (in ? f.at(r, c) : 0.0) + s;
        if (floor >= fq) return;
        const double t = (f.x_mm(c) - sweep.x0) * sweep.ux;
        if (z_line + m * t >= fq) return;
        if (t <= win.lo_a || t >= win.hi_a) return;
        if (const double cut = ball_x_cut(sweep, t, p, rho, fq); cut > 0.0) {
          worst = std::max(worst, cut);
          if (gouging) gouging->push_back({r, c});
        }
      };
      if (r < 0 || r >= f.rows || k0 < 0 || k1 >= f.cols) {
        for (int c = k0; c <= k1; ++c) sample(c);
        return;
      }
      const detail::BallRowFilter filter{.stock = s,
                                         .floor = floor,
                                         .origin_x = f.origin_x_mm,
                                         .pitch = f.pitch_mm,
                                         .x0 = sweep.x0,
                                         .ux = sweep.ux,
                                         .z_line = z_line,
                                         .slope = m,
                                         .lo_a = win.lo_a,
                                         .hi_a = win.hi_a};
      const float* row = &f.heights[f.index(r, 0)];
      for (auto bits = detail::ball_row_candidates(filter, row, k0, k1 - k0 + 1); bits != 0;
           bits &= bits - 1)
        sample(k0 + std::countr_zero(bits));
    };
    // Blocks of the current tile proven clear for all its rows (bit b: block blk_first + b).
    std::uint64_t tile_clear = 0;
    int tile_last_row = -1;
    // One tile of rows ra..rb inside the field: true when all of it is clear.
    const auto test_tile = [&](int tile, int ra, int rb) {
      tile_clear = 0, tile_last_row = rb;
      const double pa = f.y_mm(ra) - sweep.y0, pb = f.y_mm(rb) - sweep.y0;
      const double p = pa <= 0 && pb >= 0 ? 0.0 : std::min(std::abs(pa), std::abs(pb));
      if (p > R + 1e-6) return true;  // out of reach
      const double lowest_end = sweep.z_low + shape.h(std::min(p, R));
      const double offset = free_offset(std::sqrt(std::max(0.0, R * R - p * p)));
      bool all = true;
      for (int blk = blk_first; blk * kBlock <= col_hi; ++blk) {
        const int k0 = std::max({col_lo, blk * kBlock, 0});
        const int k1 = std::min({col_hi, blk * kBlock + kBlock - 1, f.cols - 1});
        const bool outside = (col_lo < 0 && blk * kBlock < 0) ||
                             (col_hi >= f.cols && blk * kBlock + kBlock - 1 >= f.cols);
        bool clear = false;
        if (stock_top && outside)
          clear = false;  // lattice points outside the field
        else if (k0 > k1)
          clear = true;  // no sample of the field here
        else
          clear = tile_max_[static_cast<std::size_t>(tile) * blocks_per_row_ + blk] + s <=
                  std::max(lowest_end, z_lowest(k0, k1) + offset) - kSpare;
        if (clear && blk - blk_first < 64) tile_clear |= std::uint64_t{1} << (blk - blk_first);
        all = all && clear;
      }
      return all;
    };
    for (int r = win.r0; r <= win.r1; ++r) {
      if (r >= 0 && r < f.rows && (r == win.r0 || r % kTileRows == 0)) {
        const int tile = r / kTileRows;
        const int rb = std::min({win.r1, f.rows - 1, tile * kTileRows + kTileRows - 1});
        if (test_tile(tile, r, rb)) {
          r = rb;
          continue;
        }
      }
      const bool row_in = r >= 0 && r < f.rows;
      if (!row_in && !stock_top) continue;
      const double p = (f.y_mm(r) - sweep.y0) * sweep.ux;
      const double rho_sq = shape.radius_sq - p * p;
      if (rho_sq < -1e-9) continue;  // no sample of the row is within reach
      const double rho = std::sqrt(std::max(0.0, rho_sq));
      const double floor = sweep.z_low + R - rho, offset = free_offset(rho);
      // The row's samples within reach lie within rho of the move's x range.
      // (Truncated, two columns to spare either way: no floor, no division per row.)
      const int kr0 =
          std::max(col_lo, static_cast<int>((bx0 - rho - f.origin_x_mm) * inv_pitch) - 2);
      const int kr1 =
          std::min(col_hi, static_cast<int>((bx1 + rho - f.origin_x_mm) * inv_pitch) + 2);
      const bool tile_rows = r <= tile_last_row;
      for (int blk = floor_div(kr0, kBlock); blk * kBlock <= kr1; ++blk) {
        const int b = blk - blk_first;
        if (tile_rows && b < 64 && (tile_clear >> b & 1)) continue;
        const int k0 = std::max(kr0, blk * kBlock), k1 = std::min(kr1, blk * kBlock + kBlock - 1);
        const bool block_in = row_in && blk >= 0 && blk < blocks_per_row_;
        double top = -1e30;
        if (block_in) top = block_max_[static_cast<std::size_t>(r) * blocks_per_row_ + blk];
        if (stock_top && (!row_in || k0 < 0 || k1 >= f.cols)) top = std::max(top, 0.0);
        if (top + s <= std::max(floor, z_lowest(k0, k1) + offset) - kSpare) continue;
        const double xk0 = f.x_mm(k0), xk1 = f.x_mm(k1);
        if (xk1 < bx0 || bx1 < xk0) {  // beyond an end: the lowest end at the block's distance
          const double dx = std::max(bx0 - xk1, xk0 - bx1), d = std::sqrt(dx * dx + p * p);
          if (d > R + 1e-6) continue;
          if (top + s <= sweep.z_low + shape.h(std::min(d, R)) - kSpare) continue;
        }
        visit_row(r, k0, k1, p, rho, sweep.z0 + offset - kSpare);
      }
    }
  };
  if (!gouging) {
    // The free minimum is the swept height itself wherever the minimiser lies inside the move:
    // at along t in [|ball_factor| R, length - |ball_factor| R]. Those columns are proven at once
    // when they clear it (ball_free_bound.h); only the columns near and beyond the ends are
    // scanned then.
    const auto [ci0, ci1] = interior_columns(sweep, f);
    if (ci0 <= ci1 && free_bound_miss(ci0, ci1, false).first == -1) {
      scan_columns(win.col_lo, std::min(win.col_hi, ci0 - 1));
      scan_columns(std::max(win.col_lo, ci1 + 1), win.col_hi);
      return worst;
    }
  }
  scan_columns(win.col_lo, win.col_hi);
  return worst;
}

}  // namespace basso::cam
