// The waterline's gouge repair (waterline_repair.h): vertices slid to the exact contour, chords
// verified by the exact swept test, gouging segments split or bridged.
#include "strategy/waterline_repair.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "simulate/swept_cutter.h"

namespace basso::cam::detail {

PointCl::PointCl(const Heightfield& field, const Tool& tool, const GougeCheckOptions& options)
    : field_(&field),
      tool_(tool),
      radius_(tool.radius_mm()),
      stock_to_leave_(options.stock_to_leave_mm),
      stock_top_(options.border == BorderMode::stock_top) {
  tile_rows_ = (field.rows + kTile - 1) / kTile;
  tile_cols_ = (field.cols + kTile - 1) / kTile;
  tile_max_.assign(static_cast<std::size_t>(tile_rows_) * tile_cols_, -1e30f);
  run_max_.assign(static_cast<std::size_t>(field.rows) * tile_cols_, -1e30f);
  for (int r = 0; r < field.rows; ++r)
    for (int c = 0; c < field.cols; ++c) {
      float& m = tile_max_[static_cast<std::size_t>(r / kTile) * tile_cols_ + c / kTile];
      m = std::max(m, field.at(r, c));
      float& run = run_max_[static_cast<std::size_t>(r) * tile_cols_ + c / kTile];
      run = std::max(run, field.at(r, c));
    }
}

double PointCl::at(double x, double y, double rim_pad_mm) const {
  const Heightfield& f = *field_;
  const CutterShape shape(tool_);
  const double p = f.pitch_mm, reach = radius_ + std::max(0.0, rim_pad_mm);
  const double reach_sq = reach * reach + 1e-9;  // the kernel's rim rule
  const double cx = (x - f.origin_x_mm) / p, cy = (y - f.origin_y_mm) / p;
  const double pad = reach - radius_;
  // The profile of the tool dilated by `pad` (its Minkowski sum with a disc): h(d - pad).
  const auto h_at = [&](double d_sq) {
    return shape.h(std::clamp(std::sqrt(d_sq) - pad, 0.0, radius_));
  };
  double best = -1e300;
  // Stock top: every lattice point off the field is material at 0; the nearest one counts: the
  // nearest lattice point in each of the four half-planes beyond the field's edges.
  if (stock_top_) {
    const double rr = std::round(cy), rc = std::round(cx);
    const double cols = f.cols, rows = f.rows;
    const double cands[4][2] = {{std::min(-1.0, rc), rr},
                                {std::max(cols, rc), rr},
                                {rc, std::min(-1.0, rr)},
                                {rc, std::max(rows, rr)}};
    for (const auto& q : cands) {
      const double dx = (q[0] - cx) * p, dy = (q[1] - cy) * p, d_sq = dx * dx + dy * dy;
      if (d_sq <= reach_sq) best = std::max(best, stock_to_leave_ - h_at(d_sq));
    }
  }
  // The field's samples, by tiles: a tile whose highest sample, at its least distance, cannot beat
  // the best is skipped. The tile holding the point goes first, so the best is high early.
  const int r0 = std::max(0, static_cast<int>(std::ceil(cy - reach / p - 1e-9)));
  const int r1 = std::min(f.rows - 1, static_cast<int>(std::floor(cy + reach / p + 1e-9)));
  const int c0 = std::max(0, static_cast<int>(std::ceil(cx - reach / p - 1e-9)));
  const int c1 = std::min(f.cols - 1, static_cast<int>(std::floor(cx + reach / p + 1e-9)));
  if (r0 > r1 || c0 > c1) return best;
  const auto tile = [&](int tr, int tc, bool first) {
    const int tr0 = std::max(r0, tr * kTile), tr1 = std::min(r1, tr * kTile + kTile - 1);
    const int tc0 = std::max(c0, tc * kTile), tc1 = std::min(c1, tc * kTile + kTile - 1);
    if (tr0 > tr1 || tc0 > tc1) return;
    if (!first) {
      const double dx = std::max({0.0, tc0 - cx, cx - tc1}) * p,
                   dy = std::max({0.0, tr0 - cy, cy - tr1}) * p;
      const double d_sq = dx * dx + dy * dy;
      if (d_sq > reach_sq) return;
      if (tile_max_[static_cast<std::size_t>(tr) * tile_cols_ + tc] + stock_to_leave_ -
              h_at(d_sq) <=
          best)
        return;
    }
    // Each row's run of the tile the same way: its highest sample at the run's least distance
    // (h is nondecreasing in the distance, so no sample of a skipped run could raise the best).
    const double run_dx = std::max({0.0, tc0 - cx, cx - tc1}) * p;
    for (int r = tr0; r <= tr1; ++r) {
      const double dy = f.y_mm(r) - y, dy_sq = dy * dy;
      if (dy_sq > reach_sq) continue;
      const double run_sq = run_dx * run_dx + dy_sq;
      if (run_sq > reach_sq || run_max_[static_cast<std::size_t>(r) * tile_cols_ + tc] +
                                       stock_to_leave_ - h_at(run_sq) <=
                                   best)
        continue;
      for (int c = tc0; c <= tc1; ++c) {
        const double fq = f.at(r, c) + stock_to_leave_;
        if (fq <= best) continue;
        const double dx = f.x_mm(c) - x, d_sq = dx * dx + dy_sq;
        if (d_sq > reach_sq) continue;
        best = std::max(best, fq - h_at(d_sq));
      }
    }
  };
  const int home_r = std::clamp(static_cast<int>(std::lround(cy)), r0, r1) / kTile;
  const int home_c = std::clamp(static_cast<int>(std::lround(cx)), c0, c1) / kTile;
  tile(home_r, home_c, true);
  for (int tr = r0 / kTile; tr <= r1 / kTile; ++tr)
    for (int tc = c0 / kTile; tc <= c1 / kTile; ++tc)
      if (tr != home_r || tc != home_c) tile(tr, tc, false);
  return best;
}

namespace {

// Do samples lo..hi of the n-part division of a→b (points at t = i / n) all pass the dilated
// point test? A run of them is first tested as one: the tool dilated by half the run's length
// more (and 1 nm for rounding) at the run's middle, at its lowest height, covers the dilated tool
// at each sample of it, so a run that passes needs no more tests and the answer is the one the
// samples give one by one. Runs longer than 8 pitches are split untested (the wider dilation
// reaches many more samples than it would save).
bool samples_clear(const LoopChecks& check, const Point3& a, const Point3& b, int n, int lo,
                   int hi) {
  const auto sample = [&](int i) {
    const double t = static_cast<double>(i) / n;
    return Point3{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
  };
  const Point3 p = sample(lo);
  if (lo == hi) return check.points.at(p.x, p.y, check.margin) <= p.z + kWaterlineGougeTolMm;
  const Point3 q = sample(hi);
  const double half = 0.5 * std::hypot(q.x - p.x, q.y - p.y);
  if (half <= 4 * check.pitch &&
      check.points.at(0.5 * (p.x + q.x), 0.5 * (p.y + q.y), check.margin + half + 1e-9) <=
          std::min(p.z, q.z) + kWaterlineGougeTolMm)
    return true;
  const int mid = lo + (hi - lo) / 2;
  return samples_clear(check, a, b, n, lo, mid) && samples_clear(check, a, b, n, mid + 1, hi);
}

}  // namespace

bool LoopChecks::clear_of_cliffs(const Point3& a, const Point3& b, bool sample) const {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  if (margin <= 0 || len < 1e-9) return true;
  // A move within one cell: its ends pass, so its midpoint is the one to test (the check guards
  // against rounding, the exact test against gouges).
  if (len <= pitch)
    return points.at(0.5 * (a.x + b.x), 0.5 * (a.y + b.y), margin) <=
           0.5 * (a.z + b.z) + kWaterlineGougeTolMm;
  // Every point of the move is within len / 2 of its midpoint: the tool dilated by that much more
  // there, at the move's lowest height, covers the dilated tool anywhere along it.
  const double z_low = std::min(a.z, b.z);
  if (points.at(0.5 * (a.x + b.x), 0.5 * (a.y + b.y), margin + 0.5 * len) <=
      z_low + kWaterlineGougeTolMm)
    return true;
  if (!sample) return false;
  // The dilated tool at every quarter pitch along the move (samples_clear: runs of them at once).
  const int n = std::max(2, static_cast<int>(std::ceil(len / (0.25 * pitch))));
  return samples_clear(*this, a, b, n, 1, n - 1);
}

bool robust_clear(const LoopChecks& check, const Point3& a, const Point3& b) {
  return check.moves.gouge_between_clear_ends_mm(a, b) <= kWaterlineGougeTolMm &&
         check.clear_of_cliffs(a, b);
}

namespace {

constexpr double kTol = kWaterlineGougeTolMm;

double point_gouge(const LoopChecks& check, const Point3& p) { return check.gouge_at(p); }

// The exact swept gouge of a move between gouge-free positions.
double move_gouge(const LoopChecks& check, const Point3& a, const Point3& b) {
  return check.moves.gouge_between_clear_ends_mm(a, b);
}

Point3 lerp(const Point3& a, const Point3& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
}

// A move with gouge g (move_gouge) is accepted when g is within rounding and it keeps clear of
// cliffs (long chords, `long_chord`, only by the midpoint test: a failing one is not worth
// sampling, a shorter chord will do).
bool accepted(const LoopChecks& check, const Point3& a, const Point3& b, double g,
              bool long_chord = false) {
  return g <= kTol && check.clear_of_cliffs(a, b, !long_chord);
}

// A gouging vertex (gouge g0 > 0 there) slid along its edge towards the low end to the exact
// contour: the gouge-free point nearest the vertex, to 0.1 % of the edge, by the Illinois variant
// of regula falsi on CL - z (bisection where it stalls). nullopt when the low end gouges.
std::optional<Point3> settle_vertex(const LoopChecks& check, const ContourVertex& v, double g0) {
  const double z = v.p.z;
  const Point3 low{v.low_x, v.low_y, z};
  const double length = std::hypot(low.x - v.p.x, low.y - v.p.y);
  // t: fraction of the way from the vertex to the low end; kept off the sample itself.
  const auto excess = [&](double t) {  // CL - z, floored so that "nothing" stays finite
    const Point3 q = lerp(v.p, low, t);
    return std::max(check.points.at(q.x, q.y, check.margin) - z, -4.0 * g0 - 1e-3);
  };
  double bad = 0.0, f_bad = g0, good = 1.0 - 1e-7;
  double f_good = excess(good);
  if (length < 1e-12 || f_good > kTol) return std::nullopt;
  int last = 0;  // which end moved last (Illinois: halve the other end's value on a repeat)
  for (int k = 0; k < 20 && good - bad > 0.001; ++k) {
    double t = (bad * f_good - good * f_bad) / (f_good - f_bad);
    if (!(t > bad && t < good) || k % 3 == 2) t = 0.5 * (bad + good);  // safeguard
    const double f = excess(t);
    if (f > kTol) {
      bad = t, f_bad = f;
      if (last == -1) f_good *= 0.5;
      last = -1;
    } else {
      good = t, f_good = f;
      if (last == 1) f_bad *= 0.5;
      last = 1;
    }
  }
  return lerp(v.p, low, good);
}

double distance_to_chord(const Point3& p, const Point3& a, const Point3& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  double u = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  return std::hypot(p.x - (a.x + u * dx), p.y - (a.y + u * dy));
}

// The midpoint of a→b raised so that both halves are accepted: by 2 g (along a short chord of a
// convex wall the CL rises like a parabola of height g, the chord's gouge, which a midpoint raised
// by 2 g clears), else by the cap; nullopt when neither passes or g > cap.
std::optional<Point3> lifted_midpoint(const LoopChecks& check, const Point3& a, const Point3& b,
                                      double g, const RepairOptions& o, bool long_chord) {
  const double cap = o.lift_cap_mm;
  if (!(cap > 0) || g > cap) return std::nullopt;
  const Point3 m = lerp(a, b, 0.5);
  const auto passes = [&](double lift) {
    const Point3 up{m.x, m.y, m.z + lift};
    return point_gouge(check, up) <= kTol &&
           accepted(check, a, up, move_gouge(check, a, up), long_chord) &&
           accepted(check, up, b, move_gouge(check, up, b), long_chord);
  };
  for (double lift : {std::min(2 * g, cap), cap})
    if (passes(lift)) return Point3{m.x, m.y, m.z + lift};
  return std::nullopt;
}

// Greedy chord simplification of a closed loop of gouge-free points. From each kept vertex a, the
// farthest k within the window whose chord stays within the tolerance of every skipped vertex
// (and skips only vertices at a's height: lifted ones stay) is found; the exact swept test then
// accepts the longest chord it verifies, straight or with a lifted midpoint (the farthest, else a
// binary search down to a + 1, which is kept unverified for repair). `verified[i]` tells whether
// segment i of the result passed.
std::vector<Point3> simplify(const std::vector<Point3>& loop, const LoopChecks& check,
                             const RepairOptions& o, std::vector<bool>& verified) {
  constexpr std::size_t kWindow = 64;
  const double tol = o.tolerance_mm;
  verified.clear();
  if (loop.size() < 5 || tol <= 0) {
    verified.assign(loop.size() > 0 ? loop.size() - 1 : 0, false);
    return loop;
  }
  std::vector<Point3> out{loop.front()};
  std::size_t a = 0;
  std::optional<Point3> mid;  // the lifted midpoint of the accepted chord, if it needs one
  const auto chord_ok = [&](std::size_t k) {
    const double g = move_gouge(check, loop[a], loop[k]);
    mid.reset();
    const bool long_chord =
        std::hypot(loop[k].x - loop[a].x, loop[k].y - loop[a].y) > 4 * check.pitch;
    if (g <= kTol) return accepted(check, loop[a], loop[k], g, long_chord);
    mid = lifted_midpoint(check, loop[a], loop[k], g, o, long_chord);
    return mid.has_value();
  };
  while (a + 1 < loop.size()) {
    std::size_t reach = a + 1;
    for (std::size_t k = a + 2; k < loop.size() && k <= a + kWindow; ++k) {
      bool ok = loop[k].z == loop[a].z;
      for (std::size_t m = a + 1; m < k && ok; ++m)
        ok = loop[m].z == loop[a].z && distance_to_chord(loop[m], loop[a], loop[k]) <= tol;
      if (!ok) break;
      reach = k;
    }
    std::size_t best = a + 1;  // unverified unless a longer chord passes
    std::optional<Point3> best_mid;
    if (reach > a + 1) {
      if (chord_ok(reach)) {
        best = reach, best_mid = mid;
      } else {
        std::size_t hi = reach;  // fails; best passes (or is a + 1)
        while (hi - best > 1) {
          const std::size_t k = (best + hi) / 2;
          if (chord_ok(k))
            best = k, best_mid = mid;
          else
            hi = k;
        }
      }
    }
    const bool ok = best > a + 1;
    if (best_mid) {
      out.push_back(*best_mid);
      verified.push_back(true);
    }
    out.push_back(loop[best]);
    verified.push_back(ok);
    a = best;
  }
  return out;
}

// The midpoint of a→b (both at the same height) moved towards the free side (unit normal n) by
// twice the least distance (found to 10 %), up to a quarter of the segment, at which the tool
// there is gouge-free.
std::optional<Point3> pushed_midpoint(const LoopChecks& check, const Point3& a, const Point3& b,
                                      bool free_on_right) {
  const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
  if (len < 1e-6) return std::nullopt;
  const double nx = (free_on_right ? dy : -dy) / len, ny = (free_on_right ? -dx : dx) / len;
  const Point3 m = lerp(a, b, 0.5);
  const auto at = [&](double t) { return Point3{m.x + t * nx, m.y + t * ny, m.z}; };
  const double t_max = 0.25 * len;
  double bad = 0.0, good = -1.0;
  for (double t = std::min(1e-4, t_max);; t = std::min(4 * t, t_max)) {
    if (point_gouge(check, at(t)) <= kTol) {
      good = t;
      break;
    }
    bad = t;
    if (t >= t_max) return std::nullopt;
  }
  // To 10 % (or 10 nm): the push is doubled below anyway.
  while (good - bad > std::max(1e-5, 0.1 * good)) {
    const double mid = 0.5 * (bad + good);
    if (point_gouge(check, at(mid)) <= kTol)
      good = mid;
    else
      bad = mid;
  }
  // Twice the least push: on a round wall (the rim of a cliff) the two halves then run along its
  // tangents instead of cutting it again.
  const double twice = std::min(2 * good, t_max);
  if (twice > good && point_gouge(check, at(twice)) <= kTol) good = twice;
  return at(good);
}

// Appends a→b made gouge-free (out ends with a; a and b are gouge-free positions): the segment
// itself when it passes, else split at a pushed midpoint (up to `depth` times), else bridged.
void append_repaired(const LoopChecks& check, const Point3& a, const Point3& b,
                     const RepairOptions& o, int depth, std::vector<Point3>& out) {
  const double g = move_gouge(check, a, b);
  if (accepted(check, a, b, g)) return out.push_back(b);
  if (const auto m = lifted_midpoint(check, a, b, g, o, false)) {
    out.push_back(*m);
    return out.push_back(b);
  }
  if (depth > 0 && a.z == b.z)
    if (const auto m = pushed_midpoint(check, a, b, o.free_on_right)) {
      append_repaired(check, a, *m, o, depth - 1, out);
      return append_repaired(check, *m, b, o, depth - 1, out);
    }
  // Raising both ends by h lowers the gouge by exactly h; rounding aside, h = g is the least lift
  // (more where the move runs beside a cliff).
  for (double lift = g + 1e-6;; lift = 2 * lift + 1e-3) {
    const Point3 a_up{a.x, a.y, a.z + lift}, b_up{b.x, b.y, b.z + lift};
    if (!accepted(check, a_up, b_up, move_gouge(check, a_up, b_up))) continue;
    out.push_back(a_up);  // straight up from a gouge-free position: gouge-free
    out.push_back(b_up);
    return out.push_back(b);  // straight down to a gouge-free position: gouge-free
  }
}

// Simplified and repaired: every segment verified or rebuilt.
std::vector<Point3> finish_loop(const std::vector<Point3>& settled, const LoopChecks& check,
                                const RepairOptions& o) {
  std::vector<bool> verified;
  const auto simple = simplify(settled, check, o, verified);
  std::vector<Point3> out;
  out.reserve(simple.size() + 8);
  out.push_back(simple.front());
  for (std::size_t i = 1; i < simple.size(); ++i) {
    if (verified[i - 1])
      out.push_back(simple[i]);
    else
      append_repaired(check, simple[i - 1], simple[i], o, 6, out);
  }
  return out;
}

}  // namespace

std::vector<Point3> repair_contour(const VertexLoop& loop, const LoopChecks& check,
                                   const RepairOptions& o) {
  if (loop.size() < 2) return {};
  std::vector<Point3> settled;
  settled.reserve(loop.size());
  for (std::size_t i = 0; i + 1 < loop.size(); ++i) {
    const ContourVertex& v = loop[i];
    const double g = point_gouge(check, v.p);
    if (g <= kTol) {
      settled.push_back(v.p);
    } else if (const auto p = settle_vertex(check, v, g)) {
      settled.push_back(*p);
    } else {
      settled.push_back({v.p.x, v.p.y, v.p.z + g});  // standing at p raised by its gouge: clear
    }
  }
  settled.push_back(settled.front());
  return finish_loop(settled, check, o);
}

std::vector<Point3> repair_loop(const std::vector<Point3>& loop, const LoopChecks& check,
                                const RepairOptions& o) {
  if (loop.size() < 2) return {};
  for (const auto& p : loop)
    if (point_gouge(check, p) > kTol) return {};
  return finish_loop(loop, check, o);
}

}  // namespace basso::cam::detail
