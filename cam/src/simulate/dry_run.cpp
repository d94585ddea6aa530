#include "basso/cam/simulate/dry_run.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <thread>

#include "basso/base/parallel.h"
#include "basso/cam/arc_geometry.h"
#include "simulate/dry_run_setup.h"
#include "simulate/swept_cutter.h"

namespace basso::cam {
namespace {

using detail::check_options;
using detail::cutters_of;
using detail::CutterShape;
using detail::kNoCut;
using detail::SegmentSweep;

// A rapid must come this much closer than its clearance before it counts: the stock is stored in
// float, so a retract from a spot the same cutter just carved may sit a rounding error below it.
constexpr double kContactEpsilon = 1e-4;  // mm

struct Segment {
  Point3 p0, p1;
  std::uint32_t move = 0;   // index into the move list
  std::uint32_t shape = 0;  // index into the cutter shapes (the move's operation's tool)
  bool rapid = false;
  bool plunge = false;  // feed going down steeper than 45 degrees
};

struct Hit {  // a finding in one band: segment, depth, where
  std::size_t segment;
  double depth;
  Point3 at;
};

struct BandResult {
  std::vector<Hit> rapid_hits;   // rapids that cut (deepest sample per segment)
  std::vector<Hit> plunge_hits;  // plunges: depth below the surface at their end point
};

// Segments between two polls of the cancel token in a band (a few hundred microseconds of work).
constexpr std::size_t kCancelPollSegments = 4096;

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

// Moves -> straight segments (arcs as chords), relative to the stock top; move_shape[i] is the
// cutter shape of moves[i].
std::vector<Segment> segments_of(const std::vector<const Move*>& moves,
                                 const std::vector<std::uint32_t>& move_shape,
                                 const DryRunOptions& o) {
  std::vector<Segment> out;
  out.reserve(moves.size());
  Point3 pos = o.start;
  pos.z -= o.stock.top_z_mm;
  for (std::size_t i = 0; i < moves.size(); ++i) {
    Move m = *moves[i];
    m.end.z -= o.stock.top_z_mm;
    m.center.z -= o.stock.top_z_mm;
    auto add = [&](const Point3& a, const Point3& b) {
      Segment s{a,
                b,
                static_cast<std::uint32_t>(i),
                move_shape[i],
                m.kind == MoveKind::rapid || m.kind == MoveKind::home,
                false};
      const double xy = std::hypot(b.x - a.x, b.y - a.y);
      s.plunge = !s.rapid && b.z < a.z && (a.z - b.z) > xy;
      out.push_back(s);
    };
    switch (m.kind) {
      case MoveKind::rapid:
      case MoveKind::home:
      case MoveKind::feed:
        add(pos, m.end);
        break;
      case MoveKind::arc_cw:
      case MoveKind::arc_ccw: {
        Point3 p = pos;
        for (const Point3& q : arc_chords(pos, m, o.chord_tolerance_mm)) {
          add(p, q);
          p = q;
        }
        break;
      }
      case MoveKind::dwell:
      case MoveKind::pause:
        break;
    }
    pos = m.end;
  }
  return out;
}

// A grid index from a double, clamped to [lo, hi] before the conversion (far-away moves).
int clamp_index(double v, int lo, int hi) {
  if (!(v >= lo)) return lo;
  if (v > hi) return hi;
  return static_cast<int>(v);
}

// Feed moves parallel to X with a ball nose (the common raster): the distance across the move is
// the same for the whole row, so rho, the lower bound and the minimiser are computed once per row
// and a sample costs one square root only when it is lowered. Same arithmetic as
// SegmentSweep::height_below.
void carve_ball_row(float* row, int c0, int c1, double x_first, double pitch, double y,
                    const SegmentSweep& sw, const CutterShape& shape, double floor_z) {
  constexpr double eps = 1e-9;
  const double p = sw.across(x_first, y), p_sq = p * p;
  const double R = shape.radius, R2 = shape.radius_sq;
  const double rho_sq = R2 - p_sq;
  if (rho_sq < -eps) return;
  const double rho = std::sqrt(std::max(0.0, rho_sq));
  const double lower_bound = sw.z_low + R - rho;
  const double w_star = sw.ball_factor * rho;
  double a = sw.along(x_first, y);
  const double da = pitch * sw.ux;
  for (int c = c0; c <= c1; ++c, a += da) {
    const double current = row[c];
    if (lower_bound >= current) continue;
    const double lo = std::max(-a, -rho);
    double hi = std::min(sw.length - a, rho);
    if (lo > hi + eps) continue;
    hi = std::max(lo, hi);
    const double w = std::clamp(w_star, lo, hi);
    const double z = sw.z0 + sw.slope * (a + w) + R - std::sqrt(std::max(0.0, R2 - (w * w + p_sq)));
    if (z < current) row[c] = static_cast<float>(std::max(z, floor_z));
  }
}

// Carves rows [row_begin, row_end) with every segment in order, each with its own cutter shape.
// Stops early (a partial band) once `cancel` is cancelled; the caller then reports cancelled.
BandResult carve_band(Heightfield& stock, const std::vector<CutterShape>& shapes,
                      const std::vector<Segment>& segments, int row_begin, int row_end,
                      double floor_z, double clearance, const CancelToken& cancel) {
  BandResult result;
  const double pitch = stock.pitch_mm;
  const double ox = stock.origin_x_mm, oy = stock.origin_y_mm;
  for (std::size_t si = 0; si < segments.size(); ++si) {
    if (si % kCancelPollSegments == 0 && cancel.cancelled()) return result;
    const Segment& s = segments[si];
    const CutterShape& shape = shapes[s.shape];
    const double R = shape.radius;
    const double band_y0 = stock.y_mm(row_begin) - R, band_y1 = stock.y_mm(row_end - 1) + R;
    const double ymin = std::min(s.p0.y, s.p1.y), ymax = std::max(s.p0.y, s.p1.y);
    if (ymax < band_y0 || ymin > band_y1) continue;
    // The stock never rises above its top (0): a segment whose tip stays above cannot cut.
    if (std::min(s.p0.z, s.p1.z) >= (s.rapid ? clearance : 0.0)) continue;
    const SegmentSweep sweep(shape, s.p0, s.p1);
    if (s.plunge) {  // surface at the end point before this segment cuts
      const int r = clamp_index(std::round((s.p1.y - oy) / pitch), -1, stock.rows);
      const int c = clamp_index(std::round((s.p1.x - ox) / pitch), -1, stock.cols);
      if (r >= row_begin && r < row_end && c >= 0 && c < stock.cols) {
        const double depth = stock.at(r, c) - s.p1.z;
        if (depth > 0) result.plunge_hits.push_back({si, depth, s.p1});
      }
    }
    const int r0 = clamp_index(std::ceil((ymin - R - oy) / pitch - 1e-9), row_begin, row_end);
    const int r1 =
        clamp_index(std::floor((ymax + R - oy) / pitch + 1e-9), row_begin - 1, row_end - 1);
    const double xmin = std::min(s.p0.x, s.p1.x) - R, xmax = std::max(s.p0.x, s.p1.x) + R;
    double deepest =
        -kNoCut;  // rapids: largest intrusion (current - z) among samples within clearance
    Point3 deepest_at{};
    for (int r = r0; r <= r1; ++r) {
      const double y = stock.y_mm(r);
      // Columns whose sample can be within R of the segment: the capsule's extent on this row.
      double lo = xmax, hi = xmin;
      for (const Point3& e : {s.p0, s.p1}) {
        const double dy = y - e.y;
        if (std::abs(dy) <= R) {
          const double half = std::sqrt(R * R - dy * dy);
          lo = std::min(lo, e.x - half);
          hi = std::max(hi, e.x + half);
        }
      }
      if (!sweep.vertical && std::abs(sweep.uy) > 1e-12) {
        // The strip |across| <= R crosses this row over an x interval centred where across = 0.
        const double x_center = s.p0.x + (y - s.p0.y) * sweep.ux / sweep.uy;
        const double half = R / std::abs(sweep.uy);
        const double along_lo = std::min(s.p0.y, s.p1.y), along_hi = std::max(s.p0.y, s.p1.y);
        if (y >= along_lo - R && y <= along_hi + R) {
          lo = std::min(lo, std::max(xmin, x_center - half));
          hi = std::max(hi, std::min(xmax, x_center + half));
        }
      } else if (!sweep.vertical && std::abs(y - s.p0.y) <= R) {
        lo = std::min(lo, xmin);
        hi = std::max(hi, xmax);
      }
      if (lo > hi) continue;
      const int c0 = clamp_index(std::floor((lo - ox) / pitch), 0, stock.cols);
      const int c1 = clamp_index(std::ceil((hi - ox) / pitch), -1, stock.cols - 1);
      float* row = &stock.heights[stock.index(r, 0)];
      if (!s.rapid && !sweep.vertical && sweep.uy == 0.0 && shape.kind == ToolKind::ball) {
        carve_ball_row(row, c0, c1, ox + c0 * pitch, pitch, y, sweep, shape, floor_z);
        continue;
      }
      const double x_first = ox + c0 * pitch;
      double a = sweep.along(x_first, y), p = sweep.across(x_first, y);
      const double da = pitch * sweep.ux, dp = -pitch * sweep.uy;
      for (int c = c0; c <= c1; ++c, a += da, p += dp) {
        const double current = row[c];
        // Rapids test against the clearance above the surface; feeds only need to go below it.
        const double z = sweep.height_below(a, p, s.rapid ? current + clearance : current);
        if (z == kNoCut) continue;
        const double x = ox + c * pitch;
        if (s.rapid && z < current + clearance - kContactEpsilon && current - z > deepest) {
          deepest = current - z;
          deepest_at = {x, y, z};
        }
        if (z < current) row[c] = static_cast<float>(std::max(z, floor_z));
      }
    }
    if (deepest > -kNoCut) result.rapid_hits.push_back({si, deepest, deepest_at});
  }
  return result;
}

// Per segment, the largest depth over all bands; then the first hit of each move.
std::vector<Hit> merge_hits(const std::vector<std::vector<Hit>>& per_band) {
  std::map<std::size_t, Hit> by_segment;
  for (const auto& band : per_band)
    for (const Hit& h : band) {
      auto [it, inserted] = by_segment.try_emplace(h.segment, h);
      if (!inserted && h.depth > it->second.depth) it->second = h;
    }
  std::vector<Hit> out;
  out.reserve(by_segment.size());
  for (const auto& [seg, h] : by_segment) out.push_back(h);
  return out;
}

}  // namespace

std::string_view to_string(WarningKind kind) {
  switch (kind) {
    case WarningKind::rapid_into_material:
      return "rapid_into_material";
    case WarningKind::deep_plunge:
      return "deep_plunge";
    case WarningKind::outside_travel:
      return "outside_travel";
  }
  return "rapid_into_material";
}

namespace {

// The dry run with each operation's tool, or `override` for every operation.
Result<DryRunReport> carve_program(const Toolpath& toolpath, const Tool* override,
                                   const DryRunOptions& options, const Heightfield* target) {
  if (auto ok = check_options(options); !ok) return std::unexpected(ok.error());
  auto cutters = cutters_of(toolpath, override);
  if (!cutters) return std::unexpected(cutters.error());
  DryRunReport report;
  // The stock grid.
  Heightfield& stock = report.stock;
  if (target && options.use_target_grid && !target->empty()) {
    stock = Heightfield(target->rows, target->cols, target->pitch_mm, 0.0f);
    stock.origin_x_mm = target->origin_x_mm;
    stock.origin_y_mm = target->origin_y_mm;
  } else {
    const double pitch = options.stock.pitch_mm;
    const double cols = std::floor(options.stock.size_x_mm / pitch + 1e-9) + 1;
    const double rows = std::floor(options.stock.size_y_mm / pitch + 1e-9) + 1;
    if (rows * cols > 400e6)
      return fail(
          ErrorCode::too_large,
          fmt("stock of %.0f x %.0f samples is over 400 million; use a larger pitch", cols, rows));
    stock = Heightfield(static_cast<int>(rows), static_cast<int>(cols), pitch, 0.0f);
    stock.origin_x_mm = options.stock.origin_x_mm;
    stock.origin_y_mm = options.stock.origin_y_mm;
  }

  std::vector<const Move*> moves;
  std::vector<std::uint32_t> move_shape;
  for (std::size_t i = 0; i < toolpath.operations.size(); ++i) {
    const Operation& op = toolpath.operations[i];
    const std::uint32_t shape = cutters->op_shape[i];
    report.operations.push_back(
        {op.name, op.tool_number, cutters->tools[shape]->name, op.moves.size()});
    for (const Move& m : op.moves) moves.push_back(&m), move_shape.push_back(shape);
  }
  const std::vector<Segment> segments = segments_of(moves, move_shape, options);
  report.moves = moves.size();
  report.segments = segments.size();
  for (const Move* m : moves) {
    if (m->kind == MoveKind::rapid || m->kind == MoveKind::home)
      ++report.rapid_moves;
    else if (m->kind == MoveKind::feed)
      ++report.feed_moves;
    else if (m->kind == MoveKind::arc_cw || m->kind == MoveKind::arc_ccw)
      ++report.arc_moves;
  }
  auto warn = [&](WarningKind kind, std::size_t& count, int line, double depth, Point3 at,
                  std::string msg) {
    if (count++ < options.max_warnings)
      report.warnings.push_back({kind, line, depth, at, std::move(msg)});
  };

  // Travel and lengths (sequential, cheap).
  std::uint32_t last_outside = UINT32_MAX;
  for (const Segment& s : segments) {
    const double len = std::hypot(s.p1.x - s.p0.x, s.p1.y - s.p0.y, s.p1.z - s.p0.z);
    (s.rapid ? report.rapid_length_mm : report.cutting_length_mm) += len;
    if (!options.check_travel || s.move == last_outside) continue;
    Point3 p = s.p1;
    p.z += options.stock.top_z_mm;
    double outside = 0;
    for (int a = 0; a < 3; ++a) {
      const double v = coordinate(p, a);
      outside = std::max({outside, coordinate(options.travel_min_mm, a) - v,
                          v - coordinate(options.travel_max_mm, a)});
    }
    if (outside > 1e-9) {
      last_outside = s.move;
      warn(WarningKind::outside_travel, report.outside_travel_count, moves[s.move]->source_line,
           outside, p,
           fmt("move ends %.3f mm outside the machine travel at X%.3f", outside, p.x) +
               fmt(" Y%.3f Z%.3f", p.y, p.z));
    }
  }

  // Carve, in row bands.
  const int hw = options.threads > 0 ? options.threads : current_executor().concurrency();
  const int bands = std::clamp(hw * 4, 1, std::max(1, stock.rows));
  std::vector<BandResult> results(static_cast<std::size_t>(bands));
  const double floor_z = -options.stock.thickness_mm;
  const ThreadExecutor workers(hw);
  parallel_for(bands,
               [&](int b0, int b1, int) {
                 for (int b = b0; b < b1; ++b) {
                   const int r0 = static_cast<int>(static_cast<long long>(stock.rows) * b / bands);
                   const int r1 =
                       static_cast<int>(static_cast<long long>(stock.rows) * (b + 1) / bands);
                   if (r1 > r0)
                     results[static_cast<std::size_t>(b)] =
                         carve_band(stock, cutters->shapes, segments, r0, r1, floor_z,
                                    options.rapid_clearance_mm, options.cancel);
                 }
               },
               {.chunk = 1, .executor = &workers});
  // Every band polls the token (a cancelled one stops each band at its next poll): no partial
  // report.
  if (options.cancel.cancelled()) return fail(ErrorCode::cancelled, "dry run cancelled");

  std::vector<std::vector<Hit>> rapid_bands, plunge_bands;
  for (auto& r : results) {
    rapid_bands.push_back(std::move(r.rapid_hits));
    plunge_bands.push_back(std::move(r.plunge_hits));
  }
  std::uint32_t last_move = UINT32_MAX;
  for (const Hit& h : merge_hits(rapid_bands)) {
    if (segments[h.segment].move == last_move) continue;
    last_move = segments[h.segment].move;
    Point3 at = h.at;
    at.z += options.stock.top_z_mm;
    warn(WarningKind::rapid_into_material, report.rapid_into_material_count,
         moves[last_move]->source_line, h.depth, at,
         h.depth > 0
             ? fmt("rapid move cuts %.3f mm into material at X%.3f Y%.3f (crash risk)", h.depth,
                   at.x, at.y)
             : fmt("rapid move passes %.3f mm above material at X%.3f Y%.3f (under the clearance)",
                   -h.depth, at.x, at.y));
  }
  last_move = UINT32_MAX;
  for (const Hit& h : merge_hits(plunge_bands)) {
    if (h.depth <= options.plunge_limit_mm || segments[h.segment].move == last_move) continue;
    last_move = segments[h.segment].move;
    Point3 at = h.at;
    at.z += options.stock.top_z_mm;
    warn(WarningKind::deep_plunge, report.deep_plunge_count, moves[last_move]->source_line, h.depth,
         at,
         fmt("feed plunge %.3f mm into the stock (limit %.3f mm)", h.depth,
             options.plunge_limit_mm));
  }
  std::stable_sort(
      report.warnings.begin(), report.warnings.end(),
      [](const DryRunWarning& a, const DryRunWarning& b) { return a.source_line < b.source_line; });

  double removed = 0.0;
  for (float h : stock.heights) removed -= h;
  report.removed_volume_mm3 = removed * stock.pitch_mm * stock.pitch_mm;

  auto time = estimate_run_time(toolpath, options.machine, options.start);
  if (!time) return std::unexpected(time.error());
  report.time = *time;
  if (target) {
    auto cmp = compare_to_target(stock, *target, options.tolerance_mm);
    if (!cmp) return std::unexpected(cmp.error());
    report.target = *cmp;
  }
  return report;
}

}  // namespace

Result<DryRunReport> dry_run(const Toolpath& toolpath, const DryRunOptions& options,
                             const Heightfield* target) {
  return carve_program(toolpath, nullptr, options, target);
}

Result<DryRunReport> dry_run(const Toolpath& toolpath, const Tool& tool,
                             const DryRunOptions& options, const Heightfield* target) {
  return carve_program(toolpath, &tool, options, target);
}

}  // namespace basso::cam
