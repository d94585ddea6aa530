#include "basso/cam/simulate/run_time_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "basso/cam/arc_geometry.h"

// GRBL 1.1 planner.c (plan_buffer_line, plan_recalculate, plan_compute_profile_parameters) and
// motion_control.c (mc_arc), with speeds in mm/s instead of GRBL's mm/min.

namespace basso::cam {
namespace {

constexpr double kLarge = 1e38;  // GRBL SOME_LARGE_VALUE

std::array<double, 3> per_second(const std::array<double, 3>& per_minute) {
  return {per_minute[0] / 60.0, per_minute[1] / 60.0, per_minute[2] / 60.0};
}

bool is_rapid(MoveKind k) { return k == MoveKind::rapid || k == MoveKind::home; }

}  // namespace

double limit_by_axes(const std::array<double, 3>& limits, const std::array<double, 3>& unit) {
  double limit = kLarge;
  for (std::size_t i = 0; i < 3; ++i)
    if (unit[i] != 0.0) limit = std::min(limit, std::abs(limits[i] / unit[i]));
  return limit;
}

double max_junction_speed_sq(const std::array<double, 3>& prev_unit,
                             const std::array<double, 3>& unit, const MachineProfile& profile) {
  double cos_theta = 0.0;
  std::array<double, 3> junction{};
  for (std::size_t i = 0; i < 3; ++i) {
    cos_theta -= prev_unit[i] * unit[i];
    junction[i] = unit[i] - prev_unit[i];
  }
  const double min_js = profile.minimum_junction_speed_mm_per_min / 60.0;
  if (cos_theta > 0.999999) return min_js * min_js;  // reversal
  if (cos_theta < -0.999999) return kLarge;          // straight on
  const double jl =
      std::sqrt(junction[0] * junction[0] + junction[1] * junction[1] + junction[2] * junction[2]);
  for (auto& j : junction) j /= jl;
  const double sin_half = std::sqrt(0.5 * (1.0 - cos_theta));
  return std::max(min_js * min_js, limit_by_axes(profile.accel_mm_per_s2, junction) *
                                       profile.junction_deviation_mm * sin_half / (1.0 - sin_half));
}

double trapezoid_time_s(double L, double v0, double vn, double v1, double a) {
  if (L <= 0.0) return 0.0;
  vn = std::max(vn, 1e-9);
  v0 = std::clamp(v0, 0.0, vn);
  v1 = std::clamp(v1, 0.0, vn);
  const double accel_d = (vn * vn - v0 * v0) / (2.0 * a);
  const double decel_d = (vn * vn - v1 * v1) / (2.0 * a);
  if (accel_d + decel_d <= L) return (vn - v0) / a + (vn - v1) / a + (L - accel_d - decel_d) / vn;
  // Triangle: peak speed where the two ramps meet (clamped when even that is infeasible).
  const double peak_sq = (2.0 * a * L + v0 * v0 + v1 * v1) / 2.0;
  const double vp = std::sqrt(std::max({peak_sq, v0 * v0, v1 * v1}));
  return (vp - v0) / a + (vp - v1) / a;
}

double distance_at(const PlannedBlock& b, double t) {
  if (t <= 0.0 || b.length_mm <= 0.0) return 0.0;
  if (t >= b.duration_s) return b.length_mm;
  const double a = b.accel_mm_per_s2, v0 = b.entry_mm_per_s, v1 = b.exit_mm_per_s;
  const double vn = b.nominal_mm_per_s, L = b.length_mm;
  const double accel_d = (vn * vn - v0 * v0) / (2.0 * a), decel_d = (vn * vn - v1 * v1) / (2.0 * a);
  double vp = vn, ta, tc;
  if (accel_d + decel_d <= L) {
    ta = (vn - v0) / a;
    tc = (L - accel_d - decel_d) / vn;
  } else {
    vp = std::sqrt(std::max(0.0, (2.0 * a * L + v0 * v0 + v1 * v1) / 2.0));
    ta = (vp - v0) / a;
    tc = 0.0;
  }
  double d;
  if (t <= ta) {
    d = v0 * t + 0.5 * a * t * t;
  } else if (t <= ta + tc) {
    d = (vp * vp - v0 * v0) / (2.0 * a) + vp * (t - ta);
  } else {
    const double td = t - ta - tc;
    d = (vp * vp - v0 * v0) / (2.0 * a) + vp * tc + vp * td - 0.5 * a * td * td;
  }
  return std::clamp(d, 0.0, L);
}

Point3 position_at(const PlannedBlock& b, double t) {
  if (b.length_mm <= 0.0) return b.end;
  const double s = distance_at(b, t) / b.length_mm;
  return {b.start.x + s * (b.end.x - b.start.x), b.start.y + s * (b.end.y - b.start.y),
          b.start.z + s * (b.end.z - b.start.z)};
}

MotionPlanner::MotionPlanner(MachineProfile profile, Point3 start)
    : profile_(std::move(profile)), position_(start) {}

std::size_t MotionPlanner::push(const Move& move) {
  const std::size_t before = next_index_;
  const Point3 from = position_;
  switch (move.kind) {
    case MoveKind::rapid:
    case MoveKind::feed:
    case MoveKind::home:
      add_line(move, from, move.end, true);
      break;
    case MoveKind::arc_cw:
    case MoveKind::arc_ccw: {
      const std::size_t n = grbl_arc_segments(from, move, profile_.arc_tolerance_mm);
      Point3 p = from;
      for (std::size_t i = 1; i < n; ++i) {
        const Point3 q = arc_point(from, move, double(i) / double(n));
        add_line(move, p, q, false);
        p = q;
      }
      add_line(move, p, move.end, true);
      break;
    }
    case MoveKind::dwell:
      add_timed(move, std::max(0.0, move.dwell_s));
      break;
    case MoveKind::pause:
      add_timed(move, 0.0);
      break;
  }
  position_ = move.end;
  ++move_count_;
  return next_index_ - before;
}

void MotionPlanner::add_line(const Move& move, const Point3& from, const Point3& to, bool last) {
  const std::array<double, 3> delta{to.x - from.x, to.y - from.y, to.z - from.z};
  const double length = std::sqrt(delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2]);
  if (length <= 1e-9) {  // GRBL drops zero-length blocks; keep the move boundary visible
    if (last && !window_.empty()) window_.back().last_of_move = true;
    return;
  }
  const std::array<double, 3> unit{delta[0] / length, delta[1] / length, delta[2] / length};
  const auto accel = profile_.accel_mm_per_s2;
  const double block_accel = limit_by_axes(accel, unit);
  const double rapid = limit_by_axes(per_second(profile_.max_rate_mm_per_min), unit);
  double nominal = is_rapid(move.kind) ? rapid : move.feed_mm_per_min / 60.0;
  nominal = std::max(std::min(nominal, rapid), profile_.minimum_feed_mm_per_min / 60.0);

  const double max_junction_sq = at_rest_ ? 0.0 : max_junction_speed_sq(prev_unit_, unit, profile_);
  const double max_entry_sq = std::min(
      {max_junction_sq, nominal * nominal, prev_nominal_mm_per_s_ * prev_nominal_mm_per_s_});

  if (window_full()) finalize_oldest();
  PlannedBlock b;
  b.index = next_index_++;
  b.source_line = move.source_line;
  b.move_index = move_count_;
  b.last_of_move = last;
  b.kind = move.kind;
  b.start = from;
  b.end = to;
  b.length_mm = length;
  b.nominal_mm_per_s = nominal;
  b.accel_mm_per_s2 = block_accel;
  window_.push_back(b);
  max_entry_sq_.push_back(window_.size() == 1 ? final_exit_mm_per_s_ * final_exit_mm_per_s_
                                              : max_entry_sq);
  prev_unit_ = unit;
  prev_nominal_mm_per_s_ = nominal;
  at_rest_ = false;
  plan_window();
}

void MotionPlanner::add_timed(const Move& move, double duration_s) {
  flush();
  PlannedBlock b;
  b.index = next_index_++;
  b.source_line = move.source_line;
  b.move_index = move_count_;
  b.kind = move.kind;
  b.start = b.end = position_;
  b.duration_s = duration_s;
  b.start_s = std::max(final_end_s_, earliest_start_s_);
  final_end_s_ = b.end_s();
  final_.push_back(b);
}

// Reverse pass then forward pass over the window (GRBL plan_recalculate, without its
// "planned pointer" shortcut, which only skips blocks whose result cannot change).
void MotionPlanner::plan_window() {
  const std::size_t n = window_.size();
  if (n == 0) return;
  double exit_sq = 0.0;  // the last block must be able to stop
  for (std::size_t k = n; k-- > 1;) {
    PlannedBlock& b = window_[k];
    const double entry_sq =
        std::min(max_entry_sq_[k], exit_sq + 2.0 * b.accel_mm_per_s2 * b.length_mm);
    b.entry_mm_per_s = std::sqrt(entry_sq);
    exit_sq = entry_sq;
  }
  window_[0].entry_mm_per_s = final_exit_mm_per_s_;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const PlannedBlock& b = window_[k];
    const double reachable =
        b.entry_mm_per_s * b.entry_mm_per_s + 2.0 * b.accel_mm_per_s2 * b.length_mm;
    PlannedBlock& next = window_[k + 1];
    if (next.entry_mm_per_s * next.entry_mm_per_s > reachable)
      next.entry_mm_per_s = std::sqrt(reachable);
  }
}

void MotionPlanner::finalize(PlannedBlock b, double exit_mm_per_s) {
  b.exit_mm_per_s = exit_mm_per_s;
  b.duration_s = trapezoid_time_s(b.length_mm, b.entry_mm_per_s, b.nominal_mm_per_s,
                                  b.exit_mm_per_s, b.accel_mm_per_s2);
  b.start_s = std::max(final_end_s_, earliest_start_s_);
  final_end_s_ = b.end_s();
  final_exit_mm_per_s_ = exit_mm_per_s;
  final_.push_back(b);
}

void MotionPlanner::finalize_oldest() {
  const double exit = window_.size() > 1 ? window_[1].entry_mm_per_s : 0.0;
  PlannedBlock b = window_.front();
  window_.pop_front();
  max_entry_sq_.pop_front();
  finalize(b, exit);
  if (!max_entry_sq_.empty()) max_entry_sq_.front() = exit * exit;
}

void MotionPlanner::flush() {
  plan_window();
  while (!window_.empty()) finalize_oldest();
  final_exit_mm_per_s_ = 0.0;
  at_rest_ = true;
  prev_nominal_mm_per_s_ = 0.0;
}

void MotionPlanner::wait_until(double time_s) {
  flush();
  earliest_start_s_ = std::max(earliest_start_s_, time_s);
}

std::vector<PlannedBlock> MotionPlanner::take_final() {
  std::vector<PlannedBlock> out(std::make_move_iterator(final_.begin()),
                                std::make_move_iterator(final_.end()));
  final_.clear();
  return out;
}

double MotionPlanner::planned_end_s() const {
  double t = std::max(final_end_s_, window_.empty() ? 0.0 : earliest_start_s_);
  for (std::size_t k = 0; k < window_.size(); ++k) {
    const PlannedBlock& b = window_[k];
    const double exit = k + 1 < window_.size() ? window_[k + 1].entry_mm_per_s : 0.0;
    t += trapezoid_time_s(b.length_mm, b.entry_mm_per_s, b.nominal_mm_per_s, exit,
                          b.accel_mm_per_s2);
  }
  return t;
}

Result<RunTimeEstimate> estimate_run_time(const Toolpath& toolpath, const MachineProfile& profile,
                                          Point3 start) {
  auto valid = validate(profile);
  if (!valid) return std::unexpected(valid.error());
  MotionPlanner planner(*valid, start);
  RunTimeEstimate est;
  auto collect = [&] {
    for (const PlannedBlock& b : planner.final_blocks()) {
      if (is_rapid(b.kind)) {
        est.rapid_s += b.duration_s;
        est.rapid_length_mm += b.length_mm;
      }
      est.length_mm += b.length_mm;
      if (b.kind != MoveKind::dwell && b.kind != MoveKind::pause) ++est.blocks;
    }
    planner.take_final();
  };
  const auto rapid_rate = per_second(valid->max_rate_mm_per_min);
  Point3 position = start;
  for (const Operation& op : toolpath.operations)
    for (const Move& m : op.moves) {
      // Feed-only time: length over the programmed feed (rapids at the axis-limited max rate).
      double len = 0.0;
      if (m.kind == MoveKind::arc_cw || m.kind == MoveKind::arc_ccw) {
        len = arc_length(position, m);
      } else if (m.kind != MoveKind::dwell && m.kind != MoveKind::pause) {
        len = std::hypot(m.end.x - position.x, m.end.y - position.y, m.end.z - position.z);
      }
      if (m.kind == MoveKind::dwell) {
        est.feed_only_s += m.dwell_s;
        est.dwell_s += m.dwell_s;
      } else if (m.kind == MoveKind::pause) {
        ++est.pauses;
      } else if (len > 0.0) {
        const std::array<double, 3> unit{(m.end.x - position.x) / len, (m.end.y - position.y) / len,
                                         (m.end.z - position.z) / len};
        const double rapid = limit_by_axes(rapid_rate, unit);
        const double v = is_rapid(m.kind)
                             ? rapid
                             : std::max(m.feed_mm_per_min, valid->minimum_feed_mm_per_min) / 60.0;
        est.feed_only_s +=
            len /
            (m.kind == MoveKind::arc_cw || m.kind == MoveKind::arc_ccw ? v : std::min(v, rapid));
      }
      planner.push(m);
      collect();
      position = m.end;
      ++est.moves;
    }
  planner.flush();
  collect();
  est.planned_s = planner.final_end_s();
  return est;
}

}  // namespace basso::cam
