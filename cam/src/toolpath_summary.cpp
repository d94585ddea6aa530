#include "basso/cam/toolpath_summary.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace basso::cam {
namespace {

// Plane coordinates (u, v) and the axis normal to the plane (w).
void split(const Point3& p, Plane plane, double& u, double& v, double& w) {
  switch (plane) {
    case Plane::xy:
      u = p.x, v = p.y, w = p.z;
      return;
    case Plane::xz:
      u = p.z, v = p.x, w = p.y;
      return;  // G18: the ZX plane
    case Plane::yz:
      u = p.y, v = p.z, w = p.x;
      return;
  }
}

double arc_length(const Point3& a, const Move& m) {
  double au = 0, av = 0, aw = 0, bu = 0, bv = 0, bw = 0, cu = 0, cv = 0, cw = 0;
  split(a, m.plane, au, av, aw);
  split(m.end, m.plane, bu, bv, bw);
  split(m.center, m.plane, cu, cv, cw);
  const double r = std::hypot(au - cu, av - cv);
  double sweep = std::atan2(bv - cv, bu - cu) - std::atan2(av - cv, au - cu);
  const bool ccw = m.kind == MoveKind::arc_ccw;
  const double two_pi = 2 * std::numbers::pi;
  if (ccw && sweep <= 1e-12) sweep += two_pi;
  if (!ccw && sweep >= -1e-12) sweep -= two_pi;
  sweep = std::abs(sweep) + two_pi * std::max(0, m.turns - 1);
  return std::hypot(r * sweep, bw - aw);
}

}  // namespace

ToolpathSummary summarize(const Toolpath& tp) {
  ToolpathSummary s;
  s.operations = tp.operations.size();
  bool have = false;
  Point3 at;
  for (const auto& op : tp.operations)
    for (const auto& m : op.moves) {
      ++s.moves;
      if (have) {
        const double line =
            std::sqrt((m.end.x - at.x) * (m.end.x - at.x) + (m.end.y - at.y) * (m.end.y - at.y) +
                      (m.end.z - at.z) * (m.end.z - at.z));
        switch (m.kind) {
          case MoveKind::rapid:
          case MoveKind::home:
            s.rapid_length_mm += line;
            break;
          case MoveKind::feed:
            s.cutting_length_mm += line;
            if (m.feed_mm_per_min > 0) s.feed_time_s += line / m.feed_mm_per_min * 60.0;
            break;
          case MoveKind::arc_cw:
          case MoveKind::arc_ccw: {
            const double len = arc_length(at, m);
            s.cutting_length_mm += len;
            if (m.feed_mm_per_min > 0) s.feed_time_s += len / m.feed_mm_per_min * 60.0;
            break;
          }
          case MoveKind::dwell:
            s.feed_time_s += m.dwell_s;
            break;
          case MoveKind::pause:
            break;
        }
      }
      s.rapid_moves += m.kind == MoveKind::rapid;
      s.retracts += have && m.kind == MoveKind::rapid && m.end.z >= tp.safe_z_mm - 1e-9 &&
                    at.z < tp.safe_z_mm - 1e-9;
      s.cutting_moves +=
          m.kind == MoveKind::feed || m.kind == MoveKind::arc_cw || m.kind == MoveKind::arc_ccw;
      if (!have) s.min = s.max = m.end;
      s.min = {std::min(s.min.x, m.end.x), std::min(s.min.y, m.end.y), std::min(s.min.z, m.end.z)};
      s.max = {std::max(s.max.x, m.end.x), std::max(s.max.y, m.end.y), std::max(s.max.z, m.end.z)};
      at = m.end;
      have = true;
    }
  return s;
}

}  // namespace basso::cam
