#include "basso/cam/strategy/linking.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "basso/base/parallel.h"

namespace basso::cam {
namespace {

double xy_distance(const Point3& a, const Point3& b) { return std::hypot(a.x - b.x, a.y - b.y); }

Move rapid(Point3 p) { return Move{.kind = MoveKind::rapid, .end = p}; }
Move feed(Point3 p, double f) {
  return Move{.kind = MoveKind::feed, .end = p, .feed_mm_per_min = f};
}

// Start a closed loop at point k (the loop's first point is repeated as its last).
void rotate_loop(Section& s, std::size_t k) {
  if (k == 0 || s.points.size() < 3) return;
  const auto at = static_cast<std::ptrdiff_t>(k);
  std::vector<Point3> out(s.points.begin() + at, s.points.end() - 1);
  out.insert(out.end(), s.points.begin(), s.points.begin() + at + 1);
  s.points = std::move(out);
  if (!s.arcs.empty()) std::rotate(s.arcs.begin(), s.arcs.begin() + at, s.arcs.end());
  if (!s.fine.empty()) {  // the repeated first point takes the new first point's flag
    std::vector<bool> fine(s.fine.begin() + at, s.fine.end() - 1);
    fine.insert(fine.end(), s.fine.begin(), s.fine.begin() + at + 1);
    s.fine = std::move(fine);
  }
}

// Least height z in [max(a.z, b.z), safe Z) at which the lifted link a -> (a, z) -> (b, z) -> b
// passes `check` in all three parts, to 1 um (bisection keeps the verified side; the check is
// monotone in z for every strategy: raising a move only raises its swept envelope); none when
// even a link just under safe Z fails.
std::optional<double> lifted_link_z(const Point3& a, const Point3& b, const LinkOptions& o,
                                    const LinkCheck& check) {
  const double lo0 = std::max(a.z, b.z);
  const double top = o.safe_z_mm - o.approach_clearance_mm;
  if (!(top > lo0)) return std::nullopt;
  const auto over = [&](double z) { return check(Point3{a.x, a.y, z}, Point3{b.x, b.y, z}); };
  if (!over(top)) return std::nullopt;
  double lo = lo0, hi = top;
  if (over(lo)) hi = lo;
  while (hi - lo > 1e-3)
    if (const double mid = 0.5 * (lo + hi); over(mid))
      hi = mid;
    else
      lo = mid;
  const Point3 a_up{a.x, a.y, hi}, b_up{b.x, b.y, hi};
  if ((hi > a.z && !check(a, a_up)) || (hi > b.z && !check(b_up, b))) return std::nullopt;
  return hi;
}

}  // namespace

void reverse_section(Section& s) {
  std::reverse(s.points.begin(), s.points.end());
  std::reverse(s.arcs.begin(), s.arcs.end());
  std::reverse(s.fine.begin(), s.fine.end());
  for (auto& a : s.arcs)
    if (a.kind != MoveKind::feed)
      a.kind = a.kind == MoveKind::arc_cw ? MoveKind::arc_ccw : MoveKind::arc_cw;
}

void order_sections(std::vector<Section>& sections, const Point3& start) {
  std::vector<Section> out;
  out.reserve(sections.size());
  std::vector<bool> used(sections.size(), false);
  Point3 at = start;
  for (std::size_t n = 0; n < sections.size(); ++n) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_i = 0, best_k = 0;
    bool best_reverse = false;
    // Is p nearer than the best so far? The squared distance first: it rules out (with a margin
    // far above its rounding) points that xy_distance would find no nearer, so the choice, ties
    // included, is exactly the one xy_distance alone makes, at a fraction of the hypot calls.
    const auto nearer = [&](const Point3& p, double& d) {
      const double dx = p.x - at.x, dy = p.y - at.y;
      if (dx * dx + dy * dy > best * best * (1.0 + 1e-9)) return false;
      d = xy_distance(at, p);
      return d < best;
    };
    double d = 0.0;
    for (std::size_t i = 0; i < sections.size(); ++i) {
      if (used[i] || sections[i].points.empty()) continue;
      const auto& pts = sections[i].points;
      if (sections[i].closed) {
        for (std::size_t k = 0; k + 1 < pts.size() || k == 0; ++k) {
          if (nearer(pts[k], d)) best = d, best_i = i, best_k = k, best_reverse = false;
          if (pts.size() < 2) break;
        }
        continue;
      }
      if (nearer(pts.front(), d)) best = d, best_i = i, best_k = 0, best_reverse = false;
      if (sections[i].reversible && nearer(pts.back(), d))
        best = d, best_i = i, best_k = 0, best_reverse = true;
    }
    if (best == std::numeric_limits<double>::infinity()) break;
    used[best_i] = true;
    Section s = std::move(sections[best_i]);
    if (best_reverse) reverse_section(s);
    if (s.closed) rotate_loop(s, best_k);
    at = s.points.back();
    out.push_back(std::move(s));
  }
  for (std::size_t i = 0; i < sections.size(); ++i)  // empty sections keep their place at the end
    if (!used[i]) out.push_back(std::move(sections[i]));
  sections = std::move(out);
}

namespace {

// How the tool gets from the end of one section to the next: straight at depth, lifted to a
// height, or retracted to safe Z.
struct LinkChoice {
  bool stay = false;
  std::optional<double> lift;
};

std::size_t entry_index(const Section& s) {
  return std::min<std::size_t>(static_cast<std::size_t>(std::max(0, s.ramp_segments)),
                               s.points.size() - 1);
}

// The link from `at` (the tool down at the end of the previous section) to section s.
LinkChoice choose_link(const Point3& at, const Section& s, const LinkOptions& options,
                       const LinkCheck& check) {
  // Staying down on a section with an entry ramp skips the ramp: the link goes to its bottom.
  const Point3& deep = s.points[entry_index(s)];
  LinkChoice c;
  c.stay = options.max_stay_down_mm > 0 && check &&
           xy_distance(at, deep) <= options.max_stay_down_mm && check(at, deep);
  // Else a lifted link: up at feed, across, down at plunge feed, all three checked.
  const double lift_reach =
      options.max_lifted_link_mm > 0 ? options.max_lifted_link_mm : options.max_stay_down_mm;
  if (!c.stay && options.lift_links && lift_reach > 0 && check &&
      xy_distance(at, deep) <= lift_reach)
    c.lift = lifted_link_z(at, deep, options, check);
  return c;
}

}  // namespace

std::vector<Move> link_sections(const std::vector<Section>& sections, const LinkOptions& options,
                                const LinkCheck& check) {
  // The links first: link i enters the i-th non-empty section from the end of the one before.
  std::vector<const Section*> cut;
  for (const auto& s : sections)
    if (!s.points.empty()) cut.push_back(&s);
  std::vector<LinkChoice> choices(cut.size());
  parallel_for(static_cast<int>(cut.size()) - 1,
               [&](int begin, int end, int) {
                 for (int i = begin; i < end; ++i)
                   choices[i + 1] = choose_link(cut[i]->points.back(), *cut[i + 1], options, check);
               },
               {.max_workers = std::max(0, options.check_threads), .chunk = 4});
  std::vector<Move> moves;
  std::size_t total = 0;
  for (const Section* s : cut) total += s->points.size() + 4;
  moves.reserve(total + 1);
  Point3 at;
  for (std::size_t i = 0; i < cut.size(); ++i) {
    const Section& s = *cut[i];
    const std::size_t entry = entry_index(s);
    const Point3& first = s.points.front();
    const Point3& deep = s.points[entry];
    const bool down = i > 0;  // tool at the end of the previous section, not retracted
    const LinkChoice& c = choices[i];
    std::size_t k = 1;
    if (c.stay) {  // a link that descends goes at plunge feed
      moves.push_back(
          feed(deep, deep.z < at.z - 1e-9 ? options.plunge_mm_per_min : options.feed_mm_per_min));
      k = entry + 1;
    } else if (c.lift) {
      if (*c.lift > at.z) moves.push_back(feed({at.x, at.y, *c.lift}, options.feed_mm_per_min));
      moves.push_back(feed({deep.x, deep.y, *c.lift}, options.feed_mm_per_min));
      if (*c.lift > deep.z) moves.push_back(feed(deep, options.plunge_mm_per_min));
      k = entry + 1;
    } else {
      if (down) moves.push_back(rapid({at.x, at.y, options.safe_z_mm}));
      moves.push_back(rapid({first.x, first.y, options.safe_z_mm}));
      const double approach =
          std::min(options.safe_z_mm, s.clear_z_mm + options.approach_clearance_mm);
      if (first.z < approach) {
        moves.push_back(rapid({first.x, first.y, approach}));
        moves.push_back(feed(first, options.plunge_mm_per_min));
      } else {
        moves.push_back(rapid(first));
      }
    }
    for (; k < s.points.size(); ++k) {
      const bool ramp = static_cast<int>(k) <= s.ramp_segments;
      Move m = feed(s.points[k], ramp ? options.plunge_mm_per_min : options.feed_mm_per_min);
      m.fine = k < s.fine.size() && s.fine[k];
      if (k - 1 < s.arcs.size() && s.arcs[k - 1].kind != MoveKind::feed)
        m.kind = s.arcs[k - 1].kind, m.center = s.arcs[k - 1].center, m.plane = s.arcs[k - 1].plane;
      moves.push_back(m);
    }
    at = s.points.back();
  }
  if (!cut.empty()) moves.push_back(rapid({at.x, at.y, options.safe_z_mm}));
  return moves;
}

}  // namespace basso::cam
