#include "strategy/pass_arcs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "basso/cam/arc_geometry.h"

namespace basso::cam::detail {
namespace {

constexpr double kGrid = 1e-3;         // centres on the 1 um grid (both dialects write it exactly)
constexpr double kMaxTilt = 1.2217;    // 70 degrees: steepest tangent of an arc
constexpr double kMaxRadius = 1000.0;  // mm: flatter arcs are lines
constexpr double kCheckSag = 2e-4;     // mm: sagitta of the check polyline's chords
// On a hill arc the check polyline's chords lie below the arc, so coarser ones only make the check
// stricter (no allowance needed): 1 um needs sqrt(5) x fewer scans than 0.2 um.
constexpr double kHillCheckSag = 1e-3;
constexpr double kRounding = 1.5e-3;  // mm: written end points (1 um) and centre rounding
constexpr int kMaxSpan = 40;          // pass vertices one arc may replace
// band_fit's trigonometry of the tilt limits (std::sin etc. are constexpr only from C++26).
const double kSinTilt = std::sin(kMaxTilt), kCosTilt = std::cos(kMaxTilt);
const double kTanSteepest = std::tan(kMaxTilt - 0.05);   // chords at least this steep: no arc
const double kTanNominalTop = std::tan(kMaxTilt - 0.3);  // tilt + 0.3 reaches kMaxTilt
const double kSin03 = std::sin(0.3), kCos03 = std::cos(0.3);

// The chord from p0 to p1 in the pass plane (x, z), its unit normal n = (-t_z, t_x) (upwards).
struct Chord {
  double mx, mz, a, tx, tz, nx, nz;
  Chord(const Point3& p0, const Point3& p1) {
    // sqrt, not hypot: pass coordinates are millimetres (no overflow), and it is 4x cheaper.
    const double dx = p1.x - p0.x, dz = p1.z - p0.z, c = std::sqrt(dx * dx + dz * dz);
    mx = 0.5 * (p0.x + p1.x), mz = 0.5 * (p0.z + p1.z), a = 0.5 * c;
    tx = dx / c, tz = dz / c, nx = -tz, nz = tx;
  }
  // Signed bulge (apex offset along n) of the circle through both ends and (x, h). The arcs
  // through the two ends are nested between them, so their height at x grows with the bulge.
  double bulge_through(double x, double h) const {
    const double qx = x - mx, qz = h - mz, d = nx * qx + nz * qz;
    if (std::abs(d) < 1e-15) return 0.0;
    // sqrt, not hypot (no overflow here: |s| < 1e300), in the innermost loop of the band fit.
    const double s = (qx * qx + qz * qz - a * a) / (2.0 * d), root = std::sqrt(s * s + a * a);
    if (d > 0) return s >= 0 ? s + root : a * a / (root - s);
    return s <= 0 ? s - root : -a * a / (root + s);
  }
};

struct Fit {
  bool line = false;
  double bulge = 0.0;
  double end_tangent = 0.0;  // direction angle in (x, z) at the end, radians
};

// Within this of the incoming direction a line is preferred to an arc (radians).
constexpr double kStraightEnough = 0.03;

class Fitter {
 public:
  Fitter(std::span<const Point3> pts, std::span<const float> cl, int first, const Heightfield& work,
         const PassCheck& check, const PassArcOptions& o)
      : pts_(pts), cl_(cl), first_(first), work_(work), check_(check), o_(o) {}

  std::vector<PassVertex> run();

 private:
  std::span<const Point3> pts_;
  std::span<const float> cl_;
  int first_;
  const Heightfield& work_;
  const PassCheck& check_;
  const PassArcOptions& o_;

  // Samples strictly between x0 and x1 (indices into cl_).
  std::pair<int, int> inner_samples(double x0, double x1) const {
    const double base = work_.x_mm(first_), p = work_.pitch_mm;
    const int k0 = std::max(0, static_cast<int>(std::floor((x0 - base) / p + 1e-9)) + 1);
    const int k1 = std::min(static_cast<int>(cl_.size()) - 1,
                            static_cast<int>(std::ceil((x1 - base) / p - 1e-9)) - 1);
    return {k0, k1};
  }
  // tangent_in: the direction angle arriving at vertex i (NaN: none, the pass starts there).
  std::optional<Fit> band_fit(int i, int j, double tangent_in) const;
  std::optional<PassVertex> verified(int i, int j, const Fit& fit) const;
};

// The bulges whose arcs lie in the band at every inner sample: the line when the chord does (band
// floor CL + lift), hill (bulge > 0) and valley arcs whose floor is raised by the nominal check
// offset. Of those, the line when it continues the incoming direction (or nothing came in), else
// the one whose start tangent turns least from it (G1 continuity: the planner's junctions are
// fast), kept a tenth of its interval inside so the exact check has room.
std::optional<Fit> Fitter::band_fit(int i, int j, double tangent_in) const {
  const Point3 &p0 = pts_[i], &p1 = pts_[j];
  const Chord c(p0, p1);
  // The chord's tilt t = atan2(tz, tx) (tx > 0: x increases along a pass) enters through its
  // sine |tz| and cosine tx only, so no trigonometric call is needed before the band is known:
  //   bmax = a tan((A - t) / 2) = a sin(A - t) / (1 + cos(A - t)),  cos_nominal = cos(t + 0.3).
  const double sin_t = std::abs(c.tz), cos_t = c.tx;
  if (!(cos_t > 0) || sin_t >= kTanSteepest * cos_t) return std::nullopt;
  const double sin_rest = kSinTilt * cos_t - kCosTilt * sin_t;  // sin(A - t)
  const double cos_rest = kCosTilt * cos_t + kSinTilt * sin_t;  // cos(A - t)
  const double bmax = c.a * sin_rest / (1.0 + cos_rest);
  const double bmin = c.a * c.a / (2.0 * kMaxRadius);
  const double cos_nominal =
      sin_t >= kTanNominalTop * cos_t ? kCosTilt : kCos03 * cos_t - kSin03 * sin_t;
  const double d_hill = 1.1 * (o_.chord_allowance_mm + 5e-4 + kRounding) / cos_nominal;
  const double d_valley = 1.1 * (kCheckSag + 5e-4 + kRounding) / cos_nominal;
  // First the line's band (top, floor_line): an empty one (top < floor_line) leaves no arc either
  // (every arc floor is the line's raised, so at or above it); a line that continues the incoming
  // direction is taken without the arcs' floors.
  double top = bmax, floor_line = -bmax;
  const auto [k0, k1] = inner_samples(p0.x, p1.x);
  for (int k = k0; k <= k1; ++k) {
    const double x = work_.x_mm(first_ + k);
    top = std::min(top, c.bulge_through(x, cl_[k] + o_.tolerance_mm - 1e-6));
    floor_line = std::max(floor_line, c.bulge_through(x, cl_[k] + o_.lift_mm));
    if (top < floor_line) return std::nullopt;
  }
  const bool line = floor_line <= 0 && 0 <= top;
  const double tilt = std::atan2(c.tz, c.tx);
  const bool have_in = std::isfinite(tangent_in);
  if (line && (!have_in || std::abs(tangent_in - tilt) <= kStraightEnough))
    return Fit{.line = true, .end_tangent = tilt};
  double floor_hill = -bmax, floor_valley = -bmax;
  for (int k = k0; k <= k1; ++k) {
    const double x = work_.x_mm(first_ + k), f = cl_[k] + o_.lift_mm;
    floor_hill = std::max(floor_hill, c.bulge_through(x, f + d_hill));
    floor_valley = std::max(floor_valley, c.bulge_through(x, f + d_valley));
  }
  const auto start_tangent = [&](double b) { return tilt + 2.0 * std::atan(b / c.a); };
  const auto fit_of = [&](double b) {
    return Fit{.bulge = b, .end_tangent = tilt - 2.0 * std::atan(b / c.a)};
  };
  std::optional<Fit> best;
  double best_turn = line ? std::abs(tangent_in - tilt) : 1e300;
  if (line) best = Fit{.line = true, .end_tangent = tilt};
  for (auto [lo, hi] : {std::pair{std::max(floor_hill, bmin), top},
                        std::pair{floor_valley, std::min(top, -bmin)}}) {
    if (!(lo <= hi)) continue;
    const double margin = 0.1 * (hi - lo);
    lo += margin, hi -= margin;
    double b = 0.5 * (lo + hi);
    if (have_in)
      b = std::clamp(c.a * std::tan(0.5 * std::clamp(tangent_in - tilt, -3.0, 3.0)), lo, hi);
    const double turn = have_in ? std::abs(tangent_in - start_tangent(b)) : 0.0;
    if (!best || turn < best_turn) best = fit_of(b), best_turn = turn;
  }
  return best;
}

// The fitted segment i -> j as a vertex, when the exact check passes (pass_arcs.h).
std::optional<PassVertex> Fitter::verified(int i, int j, const Fit& fit) const {
  const Point3 &p0 = pts_[i], &p1 = pts_[j];
  if (fit.line) {
    if (!check_.clear_between_clear_ends(p0, p1)) return std::nullopt;
    return PassVertex{.p = p1};
  }
  // Too short an arc for the controller's chords (below): rejected before any geometry.
  if (o_.chord_allowance_mm > 0 && j - i < o_.min_segments) return std::nullopt;
  const Chord c(p0, p1);
  const double b = fit.bulge, s = (b * b - c.a * c.a) / (2.0 * b);
  const double cx = c.mx + s * c.nx, cz = c.mz + s * c.nz;
  // The grid centre (of the four around the ideal one) whose radii to the two ends agree best.
  Point3 center{};
  double dr = 1e300;
  for (const double gx : {std::floor(cx / kGrid), std::ceil(cx / kGrid)})
    for (const double gz : {std::floor(cz / kGrid), std::ceil(cz / kGrid)}) {
      const Point3 q{gx * kGrid, p0.y, gz * kGrid};
      const double d =
          std::abs(std::hypot(p0.x - q.x, p0.z - q.z) - std::hypot(p1.x - q.x, p1.z - q.z));
      if (d < dr) dr = d, center = q;
    }
  const double r0 = std::hypot(p0.x - center.x, p0.z - center.z);
  const double r1 = std::hypot(p1.x - center.x, p1.z - center.z);
  // GRBL accepts radii that differ by <= 5 um; LinuxCNC by <= 0.1 % (its start is the 1 um G1 end).
  if (dr + 2.3e-3 > 5e-3 || dr + 1.4e-3 > 9.5e-4 * std::max(r0, r1)) return std::nullopt;
  const bool hill = b > 0;
  const double h0 = (p0.z - center.z) / r0, h1 = (p1.z - center.z) / r1;  // cos of the tilt
  const double cos_min = hill ? std::min(h0, h1) : std::min(-h0, -h1);
  if (!(cos_min >= std::cos(kMaxTilt))) return std::nullopt;  // not a graph over x
  const double r_top = hill ? std::max(r0, r1) : std::min(r0, r1);
  const auto [k0, k1] = inner_samples(p0.x, p1.x);
  for (int k = k0; k <= k1; ++k) {  // at or below CL + tolerance at every inner sample
    const double u = work_.x_mm(first_ + k) - center.x;
    const double z = center.z + (hill ? 1 : -1) * std::sqrt(std::max(0.0, r_top * r_top - u * u));
    if (z > cl_[k] + o_.tolerance_mm) return std::nullopt;
  }
  const Point3 apex{c.mx + b * c.nx, p0.y, c.mz + b * c.nz};
  const Move m = pass_arc_move(p0, p1, center, Plane::xz, apex, 1.0);
  const double sweep = std::abs(sweep_angle(p0, m)), r_max = std::max(r0, r1);
  const double check_sag = hill ? kHillCheckSag : kCheckSag;
  const double step = 2.0 * std::acos(std::max(0.0, 1.0 - check_sag / r_max));
  const int n = std::clamp(static_cast<int>(std::ceil(sweep / std::max(step, 1e-6))), 2, 64);
  const double sag = r_max * (1.0 - std::cos(0.5 * sweep / n));
  // GRBL's mc_arc rounds its segment count down (a short arc may be one chord): its chords'
  // deviation for this arc, or the allowance when that is larger.
  double machine = 0.0;
  if (o_.chord_allowance_mm > 0) {
    const std::size_t segs =
        std::max<std::size_t>(1, grbl_arc_segments(p0, m, o_.chord_allowance_mm));
    machine = std::max(o_.chord_allowance_mm,
                       r_max * (1.0 - std::cos(0.5 * sweep / static_cast<double>(segs))));
  }
  const double e = (hill ? machine : sag) + dr + kRounding;
  const double delta = 1.1 * e / cos_min;
  Point3 prev = p0;
  prev.z -= delta;
  // A chord at or above the verified polyline pts_[i..j] over its whole x range is gouge-free
  // without a scan: raising positions only raises the swept envelope, and the polyline's moves
  // are gouge-free (run() spans only strictly increasing x). Both are linear between the union of
  // their vertices, so comparing there decides it exactly. v: the polyline segment at the chord.
  int v = i;
  const auto polyline_at = [&](double x) {
    while (v + 1 < j && pts_[v + 1].x <= x) ++v;
    const Point3 &u = pts_[v], &w = pts_[v + 1];
    return u.z + (w.z - u.z) * ((x - u.x) / (w.x - u.x));
  };
  const auto above_polyline = [&](const Point3& from, const Point3& to) {
    if (!(from.x >= p0.x && to.x <= p1.x && from.x < to.x)) return false;
    if (from.z < polyline_at(from.x)) return false;
    for (int w = v + 1; w < j && pts_[w].x < to.x; ++w)
      if (from.z + (to.z - from.z) * ((pts_[w].x - from.x) / (to.x - from.x)) < pts_[w].z)
        return false;
    return to.z >= polyline_at(to.x);
  };
  // Each chord after the first starts where a gouge-free one ended: only its start is known clear
  // (up to the check's tolerance, which the comparison covers), so its scan window is one-sided.
  for (int k = 1; k <= n; ++k) {
    Point3 q = arc_point(p0, m, static_cast<double>(k) / n);
    q.z -= delta;
    if (!above_polyline(prev, q) &&
        !(k == 1 ? check_.clear(prev, q) : check_.clear_from_clear_start(prev, q)))
      return std::nullopt;
    prev = q;
  }
  return PassVertex{.p = p1, .arc = true, .center = center, .mid = arc_point(p0, m, 0.5)};
}

std::vector<PassVertex> Fitter::run() {
  const int n = static_cast<int>(pts_.size());
  std::vector<PassVertex> out;
  if (n == 0) return out;
  out.reserve(pts_.size());
  out.push_back({.p = pts_[0]});
  double tangent = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<int, Fit>> feasible;  // reused: one vertex's band fits
  feasible.reserve(kMaxSpan);
  for (int i = 0; i + 1 < n;) {
    feasible.clear();
    int misses = 0;
    for (int j = i + 2; j < n && j - i <= kMaxSpan; ++j) {
      if (pts_[j - 1].x <= pts_[j - 2].x + 1e-9 || pts_[j].x <= pts_[j - 1].x + 1e-9) break;
      if (const auto fit = band_fit(i, j, tangent))
        feasible.emplace_back(j, *fit), misses = 0;
      else if (++misses >= 3)
        break;
    }
    // The longest band fit first, then half as long, then the shortest.
    std::size_t tries[3], n_tries = 0;
    if (const std::size_t m = feasible.size(); m > 0) {
      tries[n_tries++] = m - 1;
      if ((m - 1) / 2 < m - 1) tries[n_tries++] = (m - 1) / 2;
      if (0 < (m - 1) / 2) tries[n_tries++] = 0;
    }
    std::optional<PassVertex> v;
    int to = i + 1;
    for (const std::size_t t : std::span(tries, n_tries)) {
      v = verified(i, feasible[t].first, feasible[t].second);
      if (v) {
        to = feasible[t].first;
        tangent = feasible[t].second.end_tangent;
        break;
      }
    }
    if (!v) {
      v = PassVertex{.p = pts_[i + 1]};
      tangent = std::atan2(pts_[i + 1].z - pts_[i].z, pts_[i + 1].x - pts_[i].x);
    }
    out.push_back(*v);
    i = to;
  }
  return out;
}

}  // namespace

std::vector<PassVertex> fit_pass_arcs(std::span<const Point3> pts, std::span<const float> cl,
                                      int first, const Heightfield& work, const PassCheck& check,
                                      const PassArcOptions& options) {
  return Fitter(pts, cl, first, work, check, options).run();
}

Move pass_arc_move(const Point3& start, const Point3& end, const Point3& center, Plane plane,
                   const Point3& through, double feed_mm_per_min) {
  Move m{.kind = MoveKind::arc_cw,
         .end = end,
         .center = center,
         .plane = plane,
         .feed_mm_per_min = feed_mm_per_min};
  const auto miss = [&](const Move& arc) {
    const Point3 q = arc_point(start, arc, 0.5);
    return std::hypot(q.x - through.x, q.y - through.y, q.z - through.z);
  };
  Move ccw = m;
  ccw.kind = MoveKind::arc_ccw;
  return miss(ccw) < miss(m) ? ccw : m;
}

}  // namespace basso::cam::detail
