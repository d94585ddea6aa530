#include "basso/cam/cl/gouge_check.h"

#include <algorithm>
#include <cmath>

#include "simulate/swept_cutter.h"

namespace basso::cam {

namespace {
constexpr double kNothing = 0.0;

// Distance between the XY box [ax0, ax1] x [ay0, ay1] and the box [bx0, bx1] x [by0, by1].
double box_distance(double ax0, double ax1, double ay0, double ay1, double bx0, double bx1,
                    double by0, double by1) {
  const double dx = std::max({0.0, bx0 - ax1, ax0 - bx1});
  const double dy = std::max({0.0, by0 - ay1, ay0 - by1});
  return std::sqrt(dx * dx + dy * dy);
}
}  // namespace

GougeChecker::GougeChecker(const Heightfield& field, const Tool& tool,
                           const GougeCheckOptions& options)
    : field_(&field), tool_(tool), options_(options) {
  blocks_per_row_ = (field.cols + kBlock - 1) / kBlock;
  block_max_.assign(static_cast<std::size_t>(field.rows) * blocks_per_row_, -1e30f);
  for (int r = 0; r < field.rows; ++r)
    for (int c = 0; c < field.cols; ++c) {
      float& m = block_max_[static_cast<std::size_t>(r) * blocks_per_row_ + c / kBlock];
      m = std::max(m, field.at(r, c));
    }
  if (tool.kind == ToolKind::ball && field.pitch_mm > 0) {
    const double R = tool.radius_mm();
    for (int k = 0; (k * field.pitch_mm) * (k * field.pitch_mm) <= R * R + 1e-6; ++k)
      ball_rho_.push_back(
          std::sqrt(std::max(0.0, R * R - (k * field.pitch_mm) * (k * field.pitch_mm))) + 1e-7);
  }
  const int tiles = (field.rows + kTileRows - 1) / kTileRows;
  tile_max_.assign(static_cast<std::size_t>(tiles) * blocks_per_row_, -1e30f);
  for (int r = 0; r < field.rows; ++r)
    for (int b = 0; b < blocks_per_row_; ++b) {
      float& m = tile_max_[static_cast<std::size_t>(r / kTileRows) * blocks_per_row_ + b];
      m = std::max(m, block_max_[static_cast<std::size_t>(r) * blocks_per_row_ + b]);
    }
}

double GougeChecker::gouge_mm(const Point3& a, const Point3& b) const {
  return scan(a, b, ClearEnds::none);
}

double GougeChecker::gouge_between_clear_ends_mm(const Point3& a, const Point3& b) const {
  return scan(a, b, ClearEnds::both);
}

bool GougeChecker::clear_between_clear_ends(const Point3& a, const Point3& b, double tol_mm) const {
  return scan(a, b, ClearEnds::both, nullptr, tol_mm) <= tol_mm;
}

double GougeChecker::gouge_from_clear_start_mm(const Point3& a, const Point3& b) const {
  return scan(a, b, ClearEnds::start);
}

std::vector<FieldSample> GougeChecker::gouging_samples(const Point3& a, const Point3& b) const {
  std::vector<FieldSample> out;
  scan(a, b, ClearEnds::none, &out);
  return out;
}

namespace {
// The along-move window (lo, hi) outside which a move with gouge-free ends cannot gouge
// (gouge_between_clear_ends_mm): lo comes from the start (samples before it see the swept height
// grow from the start on), hi from the end; unbounded on the side of an end not known clear. A
// vertical move has no along direction: only both ends clear bound it (the caller's shortcut).
std::pair<double, double> clear_ends_window(const detail::CutterShape& shape,
                                            const detail::SegmentSweep& sweep, bool start,
                                            bool end) {
  const double m = sweep.slope, R = shape.radius;
  const bool ball = shape.kind == ToolKind::ball;
  const bool along = !sweep.vertical;
  return {start && along ? (m < 0 && ball ? m * R : (m < 0 ? -1e300 : 0.0)) : -1e300,
          end && along ? (m > 0 && ball ? sweep.length + m * R : (m > 0 ? 1e300 : sweep.length))
                       : 1e300};
}
}  // namespace

double GougeChecker::gouge_on_mm(const Point3& a, const Point3& b, bool clear_ends,
                                 std::span<const FieldSample> samples) const {
  const Heightfield& f = *field_;
  const detail::CutterShape shape(tool_);
  const detail::SegmentSweep sweep(shape, a, b);
  if (clear_ends && sweep.vertical) return 0.0;
  const auto [lo_a, hi_a] = clear_ends_window(shape, sweep, clear_ends, clear_ends);
  const bool stock_top = options_.border == BorderMode::stock_top;
  double worst = kNothing;
  for (const auto [r, c] : samples) {
    const bool in = r >= 0 && r < f.rows && c >= 0 && c < f.cols;
    if (!in && !stock_top) continue;
    const double fq = (in ? f.at(r, c) : 0.0) + options_.stock_to_leave_mm;
    const double qx = f.x_mm(c), qy = f.y_mm(r);
    const double along = sweep.along(qx, qy);
    if (along <= lo_a || along >= hi_a) continue;
    const double z = sweep.height_below(along, sweep.across(qx, qy), fq);
    if (z < fq) worst = std::max(worst, fq - z);
  }
  return worst;
}

double GougeChecker::scan(const Point3& a, const Point3& b, ClearEnds ends,
                          std::vector<FieldSample>* gouging, double decide_tol) const {
  const bool clear_ends = ends != ClearEnds::none;
  const Heightfield& f = *field_;
  const detail::CutterShape shape(tool_);
  const detail::SegmentSweep sweep(shape, a, b);
  const double R = shape.radius, pitch = f.pitch_mm, s = options_.stock_to_leave_mm;
  const double bx0 = std::min(a.x, b.x), bx1 = std::max(a.x, b.x);
  const double by0 = std::min(a.y, b.y), by1 = std::max(a.y, b.y);
  const int c0 = static_cast<int>(std::floor((bx0 - R - f.origin_x_mm) / pitch)) - 1;
  const int c1 = static_cast<int>(std::ceil((bx1 + R - f.origin_x_mm) / pitch)) + 1;
  const int r0 = static_cast<int>(std::floor((by0 - R - f.origin_y_mm) / pitch)) - 1;
  const int r1 = static_cast<int>(std::ceil((by1 + R - f.origin_y_mm) / pitch)) + 1;
  const bool stock_top = options_.border == BorderMode::stock_top;
  // With clear ends, the samples that matter have their position along the move in (lo_a, hi_a).
  // Both ends clear: a vertical move's lowest point is its lower end.
  if (ends == ClearEnds::both && sweep.vertical) return 0.0;
  const auto [lo_a, hi_a] = clear_ends_window(shape, sweep, clear_ends, ends == ClearEnds::both);
  int col_lo = c0, col_hi = c1;  // along X, the window is a column range
  if (clear_ends && std::abs(sweep.uy) < 1e-12) {
    // Clamped to the scan range before converting (the window may be unbounded).
    const double span = sweep.length + R + 2 * pitch;
    const double xa = a.x + sweep.ux * std::clamp(lo_a, -span, span);
    const double xb = a.x + sweep.ux * std::clamp(hi_a, -span, span);
    col_lo =
        std::max(c0, static_cast<int>(std::floor((std::min(xa, xb) - f.origin_x_mm) / pitch)) - 1);
    col_hi =
        std::min(c1, static_cast<int>(std::ceil((std::max(xa, xb) - f.origin_x_mm) / pitch)) + 1);
  }
  // A ball moving along X (every raster pass move in its working field): gouge_scan_ball_x.cpp.
  if (shape.kind == ToolKind::ball && !sweep.vertical && sweep.uy == 0.0)
    return scan_ball_x(sweep, bx0, bx1,
                       {.r0 = r0,
                        .r1 = r1,
                        .col_lo = col_lo,
                        .col_hi = col_hi,
                        .lo_a = lo_a,
                        .hi_a = hi_a,
                        .both_clear = ends == ClearEnds::both,
                        .decide_tol = decide_tol},
                       gouging);
  double worst = kNothing;
  const auto visit = [&](int r, int c, double fq) {
    const double qx = f.x_mm(c), qy = f.y_mm(r);
    const double along = sweep.along(qx, qy);
    if (along <= lo_a || along >= hi_a) return;
    const double z = sweep.height_below(along, sweep.across(qx, qy), fq);
    if (z < fq) {
      worst = std::max(worst, fq - z);
      if (gouging) gouging->push_back({r, c});
    }
  };
  // Lowest tip height of the positions that can reach a sample of the row block x in [xa, xb] at
  // y: along the move those within the reach rho = sqrt(R^2 - p^2) of the block's along range,
  // p the block's least |across| (z is linear along the move, so the least is at an end).
  const auto local_floor = [&](double xa, double xb, double y) {
    if (sweep.vertical) return sweep.z_low;
    const double ta = sweep.along(xa, y), tb = sweep.along(xb, y);
    const double pa = sweep.across(xa, y), pb = sweep.across(xb, y);
    const double p = (pa > 0) != (pb > 0) ? 0.0 : std::min(std::abs(pa), std::abs(pb));
    const double rho = std::sqrt(std::max(0.0, R * R - p * p)) + 1e-6;
    const double s0 = std::clamp(std::min(ta, tb) - rho, 0.0, sweep.length);
    const double s1 = std::clamp(std::max(ta, tb) + rho, 0.0, sweep.length);
    return sweep.z0 + sweep.slope * (sweep.slope > 0 ? s0 : s1);
  };
  for (int r = r0; r <= r1; ++r) {
    const bool row_in = r >= 0 && r < f.rows;
    if (!row_in && !stock_top) continue;
    const double y = f.y_mm(r);
    for (int blk = static_cast<int>(std::floor(static_cast<double>(col_lo) / kBlock));
         blk * kBlock <= col_hi; ++blk) {
      const int k0 = std::max(col_lo, blk * kBlock),
                k1 = std::min(col_hi, blk * kBlock + kBlock - 1);
      // Lower bound of the swept envelope over the block's samples: lowest end + h(least distance).
      const double xk0 = f.x_mm(k0), xk1 = f.x_mm(k1);
      const double d = box_distance(bx0, bx1, by0, by1, xk0, xk1, y, y);
      if (d > R + 1e-6) continue;
      const double h_d = shape.h(std::min(d, R));
      const bool block_in = row_in && blk >= 0 && blk < blocks_per_row_;
      const bool has_outside = !row_in || k0 < 0 || k1 >= f.cols;
      double top = -1e30;
      if (block_in) top = block_max_[static_cast<std::size_t>(r) * blocks_per_row_ + blk];
      if (stock_top && has_outside) top = std::max(top, 0.0);
      // Nothing here can be touched: first the move's lowest end, then (only for blocks that
      // pass that cheap test) the lowest tip within reach of the block.
      if (top + s <= sweep.z_low + h_d - 1e-9) continue;
      if (top + s <= local_floor(xk0, xk1, y) + h_d - 1e-9) continue;
      for (int c = k0; c <= k1; ++c) {
        const bool in = row_in && c >= 0 && c < f.cols;
        if (!in && !stock_top) continue;
        visit(r, c, (in ? f.at(r, c) : 0.0) + s);
      }
    }
  }
  return worst;
}

double segment_gouge_mm(const Heightfield& field, const Tool& tool, const Point3& a,
                        const Point3& b, const GougeCheckOptions& options) {
  return GougeChecker(field, tool, options).gouge_mm(a, b);
}

}  // namespace basso::cam
