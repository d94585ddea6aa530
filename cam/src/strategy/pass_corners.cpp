#include "strategy/pass_corners.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace basso::cam::detail {
namespace {

constexpr double kGougeTolMm = kPassGougeTolMm;
constexpr double kGrid = 1e-4;  // the writer's resolution of fine G1 words (Move::fine), mm
// Shortest chamfer tried, mm: 0.02 -> 0.01 -> 0.005 -> 0.0025 (a 2.5 um chamfer still splits the
// turn; measured: less machine time than leaving the corner sharp).
constexpr double kMinChamfer = 2e-3;
constexpr double kMaxShare = 0.45;  // of a segment one chamfer may take (two never overlap)
constexpr double kMinDx = 0.2;      // |u.x| below this: a near-vertical step, left sharp

struct Chamfer {
  Point3 t1, t2;
  bool moved = false;  // on the segments to a moved vertex (pass_corners.h)
};

class Splitter {
 public:
  Splitter(std::span<const float> cl, int first, const Heightfield& work, const PassCheck& check,
           const CornerSplitOptions& o)
      : cl_(cl), first_(first), work_(work), check_(check), o_(o) {}

  // The chamfer of the corner p -> v -> q (both straight), when it passes the checks; with
  // `may_move`, a chamfer that leaves the band (valley) or gouges (hill) is tried again with v
  // moved by that much (pass_corners.h), at each distance.
  std::optional<Chamfer> split(const Point3& p, const Point3& v, const Point3& q,
                               bool may_move) const {
    const double l1 = std::hypot(v.x - p.x, v.z - p.z), l2 = std::hypot(q.x - v.x, q.z - v.z);
    if (!(l1 > 0 && l2 > 0)) return std::nullopt;
    const double u1x = (v.x - p.x) / l1, u1z = (v.z - p.z) / l1;
    const double u2x = (q.x - v.x) / l2, u2z = (q.z - v.z) / l2;
    if (u1x < kMinDx || u2x < kMinDx) return std::nullopt;
    const double cross = u1x * u2z - u1z * u2x;
    const double turn = std::atan2(std::abs(cross), u1x * u2x + u1z * u2z);
    if (turn <= o_.min_turn_rad) return std::nullopt;
    const double t0 = std::min({o_.distance_mm, kMaxShare * l1, kMaxShare * l2});
    const auto chamfer = [&](const Point3& w, double t) {
      return Chamfer{on_grid(p, w, w.x - t * u1x), on_grid(w, q, w.x + t * u2x)};
    };
    const auto ordered = [&](const Chamfer& c) {
      return c.t1.x > p.x && c.t1.x < v.x && c.t2.x > v.x && c.t2.x < q.x;
    };
    for (double t = t0; t >= kMinChamfer; t *= 0.5) {  // 0.02 ... 0.0025 mm: the longest
      const Chamfer c = chamfer(v, t);
      if (!ordered(c)) continue;
      if (excess(c.t1, c.t2) <= 0 && check_.clear(c.t1, c.t2)) return c;
      if (!may_move) continue;
      // The chamfer moves by about (1 - t / l) of the vertex's move; one grid step more for the
      // rounding.
      const double share = 1.0 - t / std::min(l1, l2);
      Point3 w = v;
      if (cross > 0) {  // valley: lowered by the chamfer's excess over the band
        const double e = excess(c.t1, c.t2);
        if (!(e > 0)) continue;
        w.z -= e / share + kGrid;
        if (!check_.clear(p, w) || !check_.clear(w, q)) continue;
      } else {  // hill: raised by the chamfer's gouge, p -> w and w -> q kept in the band
        const double g = check_.gouge_mm(c.t1, c.t2);
        if (!(g > kGougeTolMm)) continue;
        w.z += g / share + kGrid;
        if (excess(p, w) > 0 || excess(w, q) > 0) continue;
      }
      const Chamfer m = chamfer(w, t);
      if (ordered(m) && excess(m.t1, m.t2) <= 0 && check_.clear(m.t1, m.t2))
        return Chamfer{m.t1, m.t2, true};
    }
    return std::nullopt;
  }

 private:
  std::span<const float> cl_;
  int first_;
  const Heightfield& work_;
  const PassCheck& check_;
  const CornerSplitOptions& o_;

  // The point of segment a -> b (a.x < b.x) at x, on the 0.1 um grid: x to nearest, z rounded up.
  static Point3 on_grid(const Point3& a, const Point3& b, double x) {
    x = std::round(x / kGrid) * kGrid;
    const double z = a.z + (x - a.x) * (b.z - a.z) / (b.x - a.x);
    return {x, a.y, std::ceil(z / kGrid - 1e-6) * kGrid};
  }
  // Largest height of a -> b (a.x < b.x) above CL + tolerance at the samples strictly between
  // its ends (<= 0: in the band's top).
  double excess(const Point3& a, const Point3& b) const {
    const double base = work_.x_mm(first_), pitch = work_.pitch_mm;
    const int k0 = std::max(0, static_cast<int>(std::floor((a.x - base) / pitch)) + 1);
    const int k1 = std::min(static_cast<int>(cl_.size()) - 1,
                            static_cast<int>(std::ceil((b.x - base) / pitch)) - 1);
    double worst = -1e300;
    for (int k = k0; k <= k1; ++k) {
      const double x = work_.x_mm(first_ + k);
      const double z = a.z + (x - a.x) * (b.z - a.z) / (b.x - a.x);
      worst = std::max(worst, z - cl_[k] - o_.tolerance_mm);
    }
    return worst;
  }
};

}  // namespace

std::vector<PassVertex> split_pass_corners(std::span<const PassVertex> pass,
                                           std::span<const float> cl, int first,
                                           const Heightfield& work, const PassCheck& check,
                                           const CornerSplitOptions& options) {
  std::vector<PassVertex> out(pass.begin(), pass.end());
  if (!(options.min_turn_rad > 0) || pass.size() < 3) return out;
  out.clear();
  const Splitter splitter(cl, first, work, check, options);
  out.push_back(pass.front());
  bool moved = false;  // the previous corner's vertex was moved: this one's may not be
  for (std::size_t k = 1; k + 1 < pass.size(); ++k) {
    const bool straight = !pass[k].arc && !pass[k + 1].arc;
    const auto c = straight ? splitter.split(pass[k - 1].p, pass[k].p, pass[k + 1].p, !moved)
                            : std::optional<Chamfer>{};
    moved = c && c->moved;
    if (!c) {
      out.push_back(pass[k]);
      continue;
    }
    out.push_back({.p = c->t1, .fine = true});
    out.push_back({.p = c->t2, .fine = true});
  }
  out.push_back(pass.back());
  return out;
}

}  // namespace basso::cam::detail
