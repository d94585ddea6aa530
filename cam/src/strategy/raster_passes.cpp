#include "strategy/raster_passes.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <span>

#include "basso/base/parallel.h"
#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/strategy/path_simplify.h"
#include "strategy/distance_transform.h"
#include "strategy/pass_arcs.h"
#include "strategy/pass_check.h"
#include "strategy/pass_corners.h"

namespace basso::cam::detail {

std::vector<int> pass_lines(int n, int step) {
  std::vector<int> lines;
  for (int i = 0; i < n; i += std::max(1, step)) lines.push_back(i);
  if (n > 0 && lines.back() != n - 1) lines.push_back(n - 1);
  return lines;
}

Heightfield transposed(const Heightfield& f) {
  Heightfield t(f.cols, f.rows, f.pitch_mm);
  t.origin_x_mm = f.origin_y_mm;
  t.origin_y_mm = f.origin_x_mm;
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.cols; ++c) t.at(c, r) = f.at(r, c);
  if (f.has_mask()) {
    t.mask.resize(f.mask.size());
    for (int r = 0; r < f.rows; ++r)
      for (int c = 0; c < f.cols; ++c) t.mask[t.index(c, r)] = f.mask[f.index(r, c)];
  }
  return t;
}

Result<std::vector<float>> cl_column(const Heightfield& field, const Tool& tool,
                                     const ClMapOptions& cl, int c) {
  // Samples farther than the cutter's reach from column c do not matter, so a strip will do.
  const int reach =
      static_cast<int>(std::ceil((tool.radius_mm() + cl.stock_to_leave_mm) / field.pitch_mm)) + 2;
  const int c0 = std::max(0, c - reach), c1 = std::min(field.cols - 1, c + reach);
  Heightfield strip(c1 - c0 + 1, field.rows, field.pitch_mm);  // already transposed
  for (int r = 0; r < field.rows; ++r)
    for (int cc = c0; cc <= c1; ++cc) strip.at(cc - c0, r) = field.at(r, cc);
  // The strip's cut edges inside the field are beyond the reach; only its real edges use the
  // border mode, so the CL is the field's.
  ClMapOptions one = cl;
  one.threads = 1;
  return cutter_location_row(strip, tool, c - c0, one);
}

namespace {

constexpr double kGougeTolMm = kPassGougeTolMm;

// Least t in [0, t_max] with clear(t), for clear monotone in t (once clear, clear above) and
// clear(t_max) (bisection to 5e-5 mm of lift, far below the 1 um G-code resolution, keeping the
// verified side).
template <class Clear>
double least_lift(const Clear& clear, double t_max) {
  double lo = 0.0, hi = t_max;
  while (hi - lo > 5e-5)
    if (const double mid = 0.5 * (lo + hi); clear(mid))
      hi = mid;
    else
      lo = mid;
  return hi;
}

// Appends the move prev -> next, repaired so that it is gouge-free by the exact swept criterion
// (gouge_check.h). prev and next lie on adjacent samples of a lattice line, at or above the CL
// there. Raising any vertex only raises the swept envelope, so each repair is the least lift of
// one vertex, by bisection:
//  1. a vertex halfway, lifted from the chord up to the higher end at most — this bridges the CL
//     between samples (above the chord wherever the cutter's profile is pointed, V-bits) and keeps
//     the samples on the CL; used when its highest choice is verified gouge-free;
//  2. otherwise (a wall between the samples) an ascent is lifted at its start, a descent at its
//     end: the vertical part sits over a sample where the tool is at or above the CL, and the full
//     lift (level with the higher end) is gouge-free because along a lattice line every sample's
//     constraint peaks at a lattice point, so the CL between two samples never exceeds the larger.
void append_repaired(const PassCheck& check, const Point3& prev, const Point3& next,
                     std::vector<Point3>& out) {
  if (check.clear_between_clear_ends(prev, next)) return out.push_back(next);
  const bool ascent = next.z >= prev.z;
  if (check.tool().kind == ToolKind::flat) {
    // A flat end mill's CL between samples is a staircase whose step can lie anywhere between
    // them: the least lift is the full one, verified by the lattice argument below.
    out.push_back(ascent ? Point3{prev.x, prev.y, next.z} : Point3{next.x, next.y, prev.z});
    return out.push_back(next);
  }
  const double top = std::max(prev.z, next.z), chord = 0.5 * (prev.z + next.z);
  const auto mid_at = [&](double t) {
    return Point3{0.5 * (prev.x + next.x), 0.5 * (prev.y + next.y), chord + t};
  };
  // Each lift is tested over the samples its lowest version gouges (PassCheck::gouging).
  const auto under_a = check.gouging(prev, mid_at(0.0)), under_b = check.gouging(mid_at(0.0), next);
  const auto split_clear = [&](double t) {
    const Point3 m = mid_at(t);
    return check.raised_clear(prev, m, false, under_a) &&
           check.raised_clear(m, next, false, under_b);
  };
  if (split_clear(top - chord)) {
    out.push_back(mid_at(least_lift(split_clear, top - chord)));
    return out.push_back(next);
  }
  const auto under = check.gouging(prev, next);
  const auto lifted = [&](double t) {
    return ascent ? check.raised_clear({prev.x, prev.y, prev.z + t}, next, true, under)
                  : check.raised_clear(prev, {next.x, next.y, next.z + t}, true, under);
  };
  const double t = least_lift(lifted, std::abs(next.z - prev.z));
  out.push_back(ascent ? Point3{prev.x, prev.y, prev.z + t} : Point3{next.x, next.y, next.z + t});
  out.push_back(next);
}

// Rise of the CL above its chord between two samples on a smooth surface touched by the tool's
// rounded tip of radius rc: pitch^2 / 8 rc (the sagitta), with a 25 % margin; at most half the
// tolerance. Pointed and flat tips (rc = 0: V-bits, flat end mills) touch edges and spikes, where
// no such bound holds; they get a tenth of the tolerance. Only the byte count depends on it: a
// segment that still gouges is repaired.
double band_lift_mm(const Tool& tool, double pitch_mm, double tolerance_mm) {
  double rc = 0.0;
  if (tool.kind == ToolKind::ball) rc = tool.radius_mm();
  if (tool.kind == ToolKind::tapered_ball) rc = 0.5 * tool.tip_diameter_mm;
  if (tool.kind == ToolKind::bull) rc = tool.corner_radius_mm;
  const double sagitta = rc > 0 ? 1.25 * pitch_mm * pitch_mm / (8.0 * rc) : 0.1 * tolerance_mm;
  return std::min(0.5 * tolerance_mm, sagitta);
}

// Section for samples first .. first + cl_line.size() - 1 of one line of the working field (a row
// of `work`); coordinates in the real field. Each simplified segment is tested with the exact
// swept criterion; one that gouges (a steep wall between samples) is replaced by the CL polyline
// it bridged, each step repaired.
Section make_pass(std::span<const float> cl_line, int first, int line, const Heightfield& work,
                  const GougeChecker& scan, const PassGroupOptions& o) {
  const PassCheck check(scan, {.cl = cl_line,
                               .first = first,
                               .origin_x_mm = work.origin_x_mm,
                               .pitch_mm = work.pitch_mm,
                               .y_mm = work.y_mm(line)});
  const int n = static_cast<int>(cl_line.size());
  // The band is [CL + lift, CL + tolerance]: the lift covers the CL's rise above the chord between
  // samples on smooth surfaces, so few segments need repair (the repair keeps it exact anyway).
  const double lift = band_lift_mm(check.tool(), work.pitch_mm, o.tolerance_mm);
  std::vector<double> s(n), z(n);
  for (int k = 0; k < n; ++k) s[k] = k * work.pitch_mm, z[k] = cl_line[k] + lift;
  const auto kept = simplify_in_band(s, z, o.tolerance_mm - lift);
  const double across = work.y_mm(line);
  const auto at = [&](int index, double height) {
    return Point3{work.x_mm(first + index), across, height};
  };
  // Exact and cheap: along a lattice line the CL between two samples never exceeds the larger of
  // theirs (append_repaired), so a step whose lower end is at or above that is gouge-free; only
  // the other steps go to the swept test.
  const auto segment_clear = [&](const BandVertex& a, const BandVertex& b) {
    const double slope = (b.z - a.z) / (b.index - a.index);
    bool steps_clear = true;
    for (int k = a.index; k < b.index && steps_clear; ++k) {
      const double z0 = a.z + slope * (k - a.index), z1 = a.z + slope * (k + 1 - a.index);
      steps_clear = std::min(z0, z1) >= std::max<double>(cl_line[k], cl_line[k + 1]);
    }
    return steps_clear ||
           scan.clear_between_clear_ends(at(a.index, a.z), at(b.index, b.z), kGougeTolMm);
  };
  std::vector<Point3> pts;  // working-field coordinates
  pts.reserve(kept.size());
  if (!kept.empty()) pts.push_back(at(kept.front().index, kept.front().z));
  for (std::size_t i = 1; i < kept.size(); ++i) {
    const Point3 a = at(kept[i - 1].index, kept[i - 1].z), b = at(kept[i].index, kept[i].z);
    if (segment_clear(kept[i - 1], kept[i])) {
      pts.push_back(b);
      continue;
    }
    // Replaced by the lifted CL polyline it bridged, each step repaired.
    Point3 prev = a;
    for (int k = kept[i - 1].index + 1; k <= kept[i].index; ++k) {
      const Point3 next = at(k, k == kept[i].index ? kept[i].z : z[k]);
      append_repaired(check, prev, next, pts);
      prev = next;
    }
  }
  Section sec;
  const auto real = [&](const Point3& p) { return o.along_y ? Point3{p.y, p.x, p.z} : p; };
  std::vector<PassVertex> fitted;
  // Corner splitting replaces the arc refit: an arc's end corners cannot be split, and with them
  // sharp the passes plan slower than all-line passes split everywhere (docs/performance.md).
  if (o.arcs && !(o.corner_split_rad > 0)) {
    const PassArcOptions arcs{.tolerance_mm = o.tolerance_mm,
                              .lift_mm = lift,
                              .chord_allowance_mm = o.arc_chord_allowance_mm,
                              .min_segments = o.arc_min_segments};
    fitted = fit_pass_arcs(pts, cl_line, first, work, check, arcs);
  } else {
    fitted.reserve(pts.size());
    for (const auto& p : pts) fitted.push_back({.p = p});
  }
  // Twice: a corner turning more than 2 x the limit leaves two sharp ones after the first round.
  for (int round = 0; round < 2 && o.corner_split_rad > 0; ++round)
    fitted = split_pass_corners(
        fitted, cl_line, first, work, check,
        {.min_turn_rad = (round + 1) * o.corner_split_rad, .tolerance_mm = o.tolerance_mm});
  const Plane plane = o.along_y ? Plane::yz : Plane::xz;
  const bool any_arc = std::any_of(fitted.begin(), fitted.end(), [](auto& v) { return v.arc; });
  const bool any_fine = std::any_of(fitted.begin(), fitted.end(), [](auto& v) { return v.fine; });
  sec.points.reserve(fitted.size());
  for (std::size_t k = 0; k < fitted.size(); ++k) {
    const PassVertex& v = fitted[k];
    sec.points.push_back(real(v.p));
    if (any_fine) sec.fine.push_back(v.fine);
    if (k == 0 || !any_arc) continue;
    SectionArc shape;
    if (v.arc) {
      shape.center = real(v.center), shape.plane = plane;
      shape.kind =
          pass_arc_move(sec.points[k - 1], sec.points[k], shape.center, plane, real(v.mid), 1.0)
              .kind;
    }
    sec.arcs.push_back(shape);
  }
  // One-way: with an M3 spindle the not-yet-cut side (next pass, +Y for X passes, +X for Y
  // passes) must be on the cutter's right for climb milling: X passes run -X, Y passes run +Y.
  const bool forward = o.along_y == (o.cut == CutDirection::climb);
  sec.reversible = o.cut == CutDirection::zigzag;
  if (!sec.reversible && !forward) reverse_section(sec);
  return sec;
}

// The sample runs of one line that a pass cuts: all of it, or (with a reach row) the runs of
// samples from which the cutter reaches the part, gaps shorter than `bridge` samples cut through,
// each run widened by one sample so that the cutter's positions between samples are kept too.
std::vector<std::pair<int, int>> cut_runs(std::span<const unsigned char> reach, int n, int bridge) {
  if (reach.empty()) return {{0, n - 1}};
  std::vector<std::pair<int, int>> runs;
  for (int k = 0; k < n;) {
    if (!reach[k]) {
      ++k;
      continue;
    }
    int end = k;
    while (end + 1 < n && reach[end + 1]) ++end;
    const int from = std::max(0, k - 1), to = std::min(n - 1, end + 1);
    if (!runs.empty() && from - runs.back().second <= bridge)
      runs.back().second = to;
    else
      runs.emplace_back(from, to);
    k = end + 1;
  }
  return runs;
}

// Per sample of `w`: 1 where a cutter of reach `reach_mm` centred there touches a sample inside
// the mask (exact Euclidean distance transform of the mask).
std::vector<unsigned char> part_reach(const Heightfield& w, double reach_mm) {
  const auto distance = distance_transform(w.mask, w.rows, w.cols);  // samples
  const double limit = reach_mm / w.pitch_mm + 1e-9;
  std::vector<unsigned char> reach(distance.size());
  for (std::size_t i = 0; i < distance.size(); ++i) reach[i] = distance[i] <= limit;
  return reach;
}

}  // namespace

Result<PassGroup> raster_pass_group(const Heightfield& field, const Tool& tool,
                                    const ClMapOptions& cl, const PassGroupOptions& o) {
  const Heightfield work = o.along_y ? transposed(field) : Heightfield{};
  const Heightfield& w = o.along_y ? work : field;
  const auto lines = pass_lines(w.rows, o.step_samples);
  PassGroup group;
  std::vector<std::vector<Section>> line_sections(lines.size());
  // Machining boundary "relief": only where the cutter (with the allowance) reaches the part; gaps
  // shorter than the tool's diameter are cut through rather than lifted over.
  const bool limited = o.limit_to_mask && w.has_mask();
  const double reach_mm = tool.radius_mm() + cl.stock_to_leave_mm;
  const auto reach = limited ? part_reach(w, reach_mm) : std::vector<unsigned char>{};
  const int bridge = static_cast<int>(std::ceil(tool.diameter_mm / w.pitch_mm));
  std::atomic<std::size_t> done{0};
  std::mutex m;
  Error first_error;
  bool failed = false;
  // The CL rows first: nearby lines share padded bands of the field (cutter_location_rows).
  ClMapOptions rows_options = cl;
  rows_options.threads = std::max(0, o.threads);
  auto rows = cutter_location_rows(w, tool, lines, rows_options);
  if (!rows) return std::unexpected(rows.error());
  const GougeCheckOptions gouge_options{.border = cl.border,
                                        .stock_to_leave_mm = cl.stock_to_leave_mm};
  // X passes check links on the same field as the passes: one checker (block maxima) for both.
  auto pass_checker = std::make_shared<const GougeChecker>(w, tool, gouge_options);
  const GougeChecker& pass_check = *pass_checker;
  // One pass line: its cut runs and sections (independent of every other line).
  const auto one_line = [&](std::size_t i) {
    if (cl.cancel.cancelled()) {
      std::lock_guard lock(m);
      if (!failed) failed = true, first_error = Error{ErrorCode::cancelled, "CL row cancelled"};
      return;
    }
    const std::span<const float> cl_line((*rows)[i]);
    const auto reach_row = limited ? std::span(reach).subspan(w.index(lines[i], 0), w.cols)
                                   : std::span<const unsigned char>{};
    for (const auto& [from, to] : cut_runs(reach_row, w.cols, bridge))
      line_sections[i].push_back(
          make_pass(cl_line.subspan(from, to - from + 1), from, lines[i], w, pass_check, o));
    const std::size_t d = done.fetch_add(1) + 1;
    if (o.progress && (d % 8 == 0 || d == lines.size())) {
      std::lock_guard lock(m);
      o.progress(o.progress_offset + o.progress_scale * static_cast<double>(d) / lines.size());
    }
  };
  // Lines cost unevenly (walls need repairs, arcs checks): pulled one at a time by the workers.
  parallel_for(static_cast<int>(lines.size()),
               [&](int begin, int end, int) {
                 for (int i = begin; i < end; ++i) one_line(static_cast<std::size_t>(i));
               },
               {.max_workers = std::max(0, o.threads), .chunk = 1});
  if (failed) return std::unexpected(first_error);
  for (auto& sections : line_sections)
    for (auto& sec : sections) group.sections.push_back(std::move(sec));

  // Links run along the field's edge lines perpendicular to the passes (the first and last column
  // for X passes, the first and last row for Y passes) and stay down only when the exact swept
  // test finds them gouge-free.
  const bool along_y = o.along_y;
  const double pitch = field.pitch_mm;
  const double fixed_lo = along_y ? field.origin_y_mm : field.origin_x_mm;
  const double fixed_hi = fixed_lo + (along_y ? field.rows - 1 : field.cols - 1) * pitch;
  auto field_check = along_y ? std::make_shared<const GougeChecker>(field, tool, gouge_options)
                             : std::move(pass_checker);
  group.link_check = [=](const Point3& a, const Point3& b) {
    const double fa = along_y ? a.y : a.x, fb = along_y ? b.y : b.x;
    if (std::abs(fa - fb) > 1e-9) return false;
    if (std::abs(fa - fixed_lo) >= 1e-9 && std::abs(fa - fixed_hi) >= 1e-9) return false;
    return field_check->clear_between_clear_ends(a, b, kGougeTolMm);
  };
  return group;
}

}  // namespace basso::cam::detail
