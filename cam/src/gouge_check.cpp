#include "basso/cam/gouge_check.h"

#include <algorithm>
#include <cmath>

#include "swept_cutter.h"

namespace basso::cam {

namespace {
constexpr double kNothing = 0.0;

// Distance between the XY box [ax0, ax1] x [ay0, ay1] and the box [bx0, bx1] x [by0, by1].
double box_distance(double ax0, double ax1, double ay0, double ay1, double bx0, double bx1, double by0,
                    double by1) {
  const double dx = std::max({0.0, bx0 - ax1, ax0 - bx1});
  const double dy = std::max({0.0, by0 - ay1, ay0 - by1});
  return std::sqrt(dx * dx + dy * dy);
}
// The per-sample loop for the common case, a ball moving along X (raster passes): the row's
// across distance, and so rho = sqrt(R^2 - p^2), is fixed, and the loop is branch-free so that
// GCC vectorises it. The same arithmetic as SegmentSweep::height_below's ball branch.
struct BallRow {
  double origin_x, pitch;    // the field's x of column 0, spacing
  double x0, ux;             // the move's start x and direction (+1 or -1)
  double lo_a, hi_a;         // window of positions along the move that count
  double length, z0, slope, z_low, ball_factor;
  double R, R_sq, p_sq, rho;
  double stock_to_leave;
};

// Compiled for x86-64-v3 and the baseline, picked at load time (off under the sanitizers, whose
// start-up runs after ifunc resolution). This file builds with -fno-math-errno and
// -fno-trapping-math (cam/CMakeLists.txt), without which GCC keeps the loop scalar.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define BASSO_GOUGE_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define BASSO_GOUGE_CLONES
#endif

constexpr int kRowBlock = 16;  // >= GougeChecker::kBlock (static_assert in scan)

// Largest f(q) - swept(q) (0 if none) over the samples of columns first .. first + n - 1 of a row
// (heights[0 .. n)), n <= kRowBlock.
BASSO_GOUGE_CLONES double ball_block_excess(const float* heights, int first, int n, const BallRow& b) {
  // Plain selects and no short-circuits, so that GCC if-converts and vectorises the loop.
  double excess[kRowBlock];
  const double row_floor = b.z_low + b.R - b.rho;  // lowest conceivable cutter point in the row
  const double target = b.ball_factor * b.rho;
  for (int i = 0; i < n; ++i) {
    const double fq = static_cast<double>(heights[i]) + b.stock_to_leave;
    const double a = (b.origin_x + (first + i) * b.pitch - b.x0) * b.ux;  // as Heightfield::x_mm
    double lo = -a;
    lo = lo < -b.rho ? -b.rho : lo;
    double hi_raw = b.length - a;
    hi_raw = hi_raw > b.rho ? b.rho : hi_raw;
    const double hi = hi_raw < lo ? lo : hi_raw;
    double w = target < lo ? lo : target;
    w = w > hi ? hi : w;
    double room = b.R_sq - (w * w + b.p_sq);
    room = room < 0.0 ? 0.0 : room;
    const double z = b.z0 + b.slope * (a + w) + b.R - std::sqrt(room);
    const int counts = static_cast<int>(a > b.lo_a) & static_cast<int>(a < b.hi_a) &
                       static_cast<int>(lo <= hi_raw + 1e-9) & static_cast<int>(fq > row_floor) &
                       static_cast<int>(z < fq);
    excess[i] = counts != 0 ? fq - z : 0.0;
  }
  double worst = 0.0;
  for (int i = 0; i < n; ++i) worst = excess[i] > worst ? excess[i] : worst;
  return worst;
}

}  // namespace

GougeChecker::GougeChecker(const Heightfield& field, const Tool& tool, const GougeCheckOptions& options)
    : field_(&field), tool_(tool), options_(options) {
  blocks_per_row_ = (field.cols + kBlock - 1) / kBlock;
  block_max_.assign(static_cast<std::size_t>(field.rows) * blocks_per_row_, -1e30f);
  for (int r = 0; r < field.rows; ++r)
    for (int c = 0; c < field.cols; ++c) {
      float& m = block_max_[static_cast<std::size_t>(r) * blocks_per_row_ + c / kBlock];
      m = std::max(m, field.at(r, c));
    }
}

double GougeChecker::gouge_mm(const Point3& a, const Point3& b) const { return scan(a, b, false); }

double GougeChecker::gouge_between_clear_ends_mm(const Point3& a, const Point3& b) const {
  return scan(a, b, true);
}

double GougeChecker::scan(const Point3& a, const Point3& b, bool clear_ends) const {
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
  double lo_a = -1e300, hi_a = 1e300;
  if (clear_ends) {
    if (sweep.vertical) return 0.0;  // its lowest point is its lower end
    const double m = sweep.slope;
    const bool ball = shape.kind == ToolKind::ball;
    lo_a = m < 0 && ball ? m * R : (m < 0 ? -1e300 : 0.0);
    hi_a = m > 0 && ball ? sweep.length + m * R : (m > 0 ? 1e300 : sweep.length);
  }
  int col_lo = c0, col_hi = c1;  // along X, the window is a column range
  if (clear_ends && std::abs(sweep.uy) < 1e-12) {
    // Clamped to the scan range before converting (the window may be unbounded).
    const double span = sweep.length + R + 2 * pitch;
    const double xa = a.x + sweep.ux * std::clamp(lo_a, -span, span);
    const double xb = a.x + sweep.ux * std::clamp(hi_a, -span, span);
    col_lo = std::max(c0, static_cast<int>(std::floor((std::min(xa, xb) - f.origin_x_mm) / pitch)) - 1);
    col_hi = std::min(c1, static_cast<int>(std::ceil((std::max(xa, xb) - f.origin_x_mm) / pitch)) + 1);
  }
  double worst = kNothing;
  const auto visit = [&](int r, int c, double fq) {
    const double qx = f.x_mm(c), qy = f.y_mm(r);
    const double along = sweep.along(qx, qy);
    if (along <= lo_a || along >= hi_a) return;
    const double z = sweep.height_below(along, sweep.across(qx, qy), fq);
    if (z < fq) worst = std::max(worst, fq - z);
  };
  static_assert(kBlock <= kRowBlock);
  const bool ball_along_x = shape.kind == ToolKind::ball && !sweep.vertical && sweep.uy == 0.0;
  BallRow ball_row{.origin_x = f.origin_x_mm, .pitch = pitch, .x0 = sweep.x0, .ux = sweep.ux, .lo_a = lo_a, .hi_a = hi_a,
                   .length = sweep.length, .z0 = sweep.z0, .slope = sweep.slope, .z_low = sweep.z_low,
                   .ball_factor = sweep.ball_factor, .R = R, .R_sq = shape.radius_sq, .stock_to_leave = s};
  for (int r = r0; r <= r1; ++r) {
    const bool row_in = r >= 0 && r < f.rows;
    if (!row_in && !stock_top) continue;
    const double y = f.y_mm(r);
    int row_lo = col_lo, row_hi = col_hi;
    if (ball_along_x) {  // the row is reached from positions within rho of its samples' projection
      const double p = (y - sweep.y0) * sweep.ux;
      ball_row.p_sq = p * p;
      if (ball_row.R_sq - ball_row.p_sq < -1e-9) continue;  // out of reach of the whole move
      const double rho = ball_row.rho = std::sqrt(std::max(0.0, ball_row.R_sq - ball_row.p_sq));
      row_lo = std::max(col_lo, static_cast<int>(std::floor((bx0 - rho - f.origin_x_mm) / pitch)) - 1);
      row_hi = std::min(col_hi, static_cast<int>(std::ceil((bx1 + rho - f.origin_x_mm) / pitch)) + 1);
    }
    for (int blk = static_cast<int>(std::floor(static_cast<double>(row_lo) / kBlock));
         blk * kBlock <= row_hi; ++blk) {
      const int k0 = std::max(row_lo, blk * kBlock), k1 = std::min(row_hi, blk * kBlock + kBlock - 1);
      // Lower bound of the swept envelope over the block's samples. Any tool: lowest end +
      // h(least distance). Ball along X: the lowest tip within rho of the samples' positions along
      // the move + h(|p|) = R - rho (the cutter's lowest point over a sample at across distance p).
      double floor_z;
      if (ball_along_x) {
        const double pa = (f.x_mm(k0) - sweep.x0) * sweep.ux, pb = (f.x_mm(k1) - sweep.x0) * sweep.ux;
        const double lo = std::clamp(std::min(pa, pb) - ball_row.rho, 0.0, sweep.length);
        const double hi = std::clamp(std::max(pa, pb) + ball_row.rho, 0.0, sweep.length);
        floor_z = sweep.z0 + sweep.slope * (sweep.slope > 0 ? lo : hi) + R - ball_row.rho;
      } else {
        const double d = box_distance(bx0, bx1, by0, by1, f.x_mm(k0), f.x_mm(k1), y, y);
        if (d > R + 1e-6) continue;
        floor_z = sweep.z_low + shape.h(std::min(d, R));
      }
      const bool block_in = row_in && blk >= 0 && blk < blocks_per_row_;
      const bool has_outside = !row_in || k0 < 0 || k1 >= f.cols;
      double top = -1e30;
      if (block_in) top = block_max_[static_cast<std::size_t>(r) * blocks_per_row_ + blk];
      if (stock_top && has_outside) top = std::max(top, 0.0);
      if (top + s <= floor_z - 1e-9) continue;  // nothing here can be touched
      if (ball_along_x && block_in && !has_outside) {
        worst = std::max(worst, ball_block_excess(f.heights.data() + f.index(r, k0), k0, k1 - k0 + 1, ball_row));
        continue;
      }
      for (int c = k0; c <= k1; ++c) {
        const bool in = row_in && c >= 0 && c < f.cols;
        if (!in && !stock_top) continue;
        visit(r, c, (in ? f.at(r, c) : 0.0) + s);
      }
    }
  }
  return worst;
}

double segment_gouge_mm(const Heightfield& field, const Tool& tool, const Point3& a, const Point3& b,
                        const GougeCheckOptions& options) {
  return GougeChecker(field, tool, options).gouge_mm(a, b);
}

}  // namespace basso::cam
