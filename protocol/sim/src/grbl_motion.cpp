// The simulated GRBL controller's motion: GRBL's planner and the stepper's velocity profiles in
// machine time. See grbl_motion.h for the model.
#include "grbl_motion.h"

#include <algorithm>
#include <cmath>

namespace basso::sim {
namespace {

bool is_rapid(cam::MoveKind kind) {
  return kind == cam::MoveKind::rapid || kind == cam::MoveKind::home;
}

}  // namespace

GrblMotion::GrblMotion(const cam::MachineProfile& profile, cam::Point3 position)
    : profile_(profile), splitter_(profile, position), position_(position) {}

void GrblMotion::push(const cam::Move& move) {
  splitter_.push(move);
  splitter_.flush();
  const std::array<double, 3> max_rate{profile_.max_rate_mm_per_min[0] / 60.0,
                                       profile_.max_rate_mm_per_min[1] / 60.0,
                                       profile_.max_rate_mm_per_min[2] / 60.0};
  for (const cam::PlannedBlock& pb : splitter_.take_final()) {
    MotionBlock b;
    b.source_line = pb.source_line;
    b.start = pb.start;
    b.end = pb.end;
    if (pb.kind == cam::MoveKind::dwell || pb.kind == cam::MoveKind::pause) {
      b.timed = true;
      b.dwell_s = pb.duration_s;
    } else {
      b.length_mm = pb.length_mm;
      const std::array<double, 3> unit{(pb.end.x - pb.start.x) / pb.length_mm,
                                       (pb.end.y - pb.start.y) / pb.length_mm,
                                       (pb.end.z - pb.start.z) / pb.length_mm};
      b.rapid = is_rapid(pb.kind);
      b.accel_mm_per_s2 = pb.accel_mm_per_s2;
      b.rapid_mm_per_s = cam::limit_by_axes(max_rate, unit);
      b.programmed_mm_per_s = b.rapid ? b.rapid_mm_per_s : move.feed_mm_per_min / 60.0;
      // Junction speed (planner.c plan_buffer_line); a block entering an empty buffer (or after
      // a dwell) starts from rest.
      if (!blocks_.empty() && !blocks_.back().timed)
        b.max_junction_sq = cam::max_junction_speed_sq(prev_unit_, unit, profile_);
      prev_unit_ = unit;
    }
    if (blocks_.empty()) {
      remaining_ = b.timed ? b.dwell_s : b.length_mm;
      speed_ = 0.0;
    }
    blocks_.push_back(b);
  }
  plan();
}

double GrblMotion::nominal_of(const MotionBlock& b) const {
  double v = b.rapid ? b.rapid_mm_per_s * rapid_percent_ / 100.0
                     : std::min(b.programmed_mm_per_s * feed_percent_ / 100.0, b.rapid_mm_per_s);
  return std::max(v, profile_.minimum_feed_mm_per_min / 60.0);
}

// planner_recalculate over the whole buffer (without GRBL's "planned pointer", which only skips
// blocks whose result cannot change), with the running block's entry fixed at the actual speed.
void GrblMotion::plan() {
  const std::size_t n = blocks_.size();
  for (auto& b : blocks_)
    if (!b.timed) b.nominal_mm_per_s = nominal_of(b);
  double exit_sq = 0.0;  // the last block must be able to stop
  for (std::size_t k = n; k-- > 1;) {
    MotionBlock& b = blocks_[k];
    const MotionBlock& prev = blocks_[k - 1];
    if (b.timed || prev.timed) {
      b.entry_sq = 0.0;
    } else {
      const double max_entry = std::min({b.max_junction_sq, b.nominal_mm_per_s * b.nominal_mm_per_s,
                                         prev.nominal_mm_per_s * prev.nominal_mm_per_s});
      b.entry_sq = std::min(max_entry, exit_sq + 2.0 * b.accel_mm_per_s2 * b.length_mm);
    }
    exit_sq = b.entry_sq;
  }
  if (n == 0) return;
  const MotionBlock& front = blocks_.front();
  double reach_sq = front.timed ? 0.0 : speed_ * speed_ + 2.0 * front.accel_mm_per_s2 * remaining_;
  for (std::size_t k = 1; k < n; ++k) {
    MotionBlock& b = blocks_[k];
    b.entry_sq = std::min(b.entry_sq, reach_sq);
    reach_sq = b.timed ? 0.0 : b.entry_sq + 2.0 * b.accel_mm_per_s2 * b.length_mm;
  }
}

void GrblMotion::set_overrides(int feed_percent, int rapid_percent) {
  feed_percent_ = feed_percent;
  rapid_percent_ = rapid_percent;
  plan();
}

void GrblMotion::feed_hold() {
  if (hold_ != HoldPhase::none) return;
  hold_ = moving() && speed_ > 0.0 ? HoldPhase::decelerating : HoldPhase::complete;
}

bool GrblMotion::resume() {
  if (hold_ != HoldPhase::complete) return false;
  hold_ = HoldPhase::none;
  plan();  // plan_cycle_reinitialize: from rest
  return true;
}

bool GrblMotion::moving() const { return !blocks_.empty() && !blocks_.front().timed; }

Ramp GrblMotion::front_ramp() const {
  const MotionBlock& b = blocks_.front();
  double exit = 0.0;
  if (blocks_.size() > 1 && !blocks_[1].timed) exit = std::sqrt(blocks_[1].entry_sq);
  return plan_ramp(speed_, remaining_, b.nominal_mm_per_s, exit, b.accel_mm_per_s2,
                   hold_ == HoldPhase::decelerating);
}

void GrblMotion::finish_front() {
  position_ = blocks_.front().end;
  blocks_.pop_front();
  if (blocks_.empty() || blocks_.front().timed) speed_ = 0.0;
  if (!blocks_.empty())
    remaining_ = blocks_.front().timed ? blocks_.front().dwell_s : blocks_.front().length_mm;
  plan();
}

void GrblMotion::advance(double dt_s) {
  // Zero-length events (a G4 P0, a hold begun at rest) happen even when no time passes.
  while (!blocks_.empty() && hold_ != HoldPhase::complete &&
         (dt_s > 0.0 || time_to_event_s() <= 0.0)) {
    if (blocks_.front().timed) {
      if (hold_ == HoldPhase::decelerating) {  // at rest already: the hold is complete
        hold_ = HoldPhase::complete;
        break;
      }
      const double step = std::min(dt_s, remaining_);
      remaining_ -= step;
      dt_s -= step;
      run_s_ += step;
      if (remaining_ <= 0.0) finish_front();
      continue;
    }
    const Ramp ramp = front_ramp();
    const double duration = ramp.duration_s();
    if (duration <= dt_s) {
      dt_s -= duration;
      run_s_ += duration;
      if (ramp.stops_inside) {
        remaining_ = std::max(0.0, remaining_ - ramp.distance_mm());
        speed_ = 0.0;
        hold_ = HoldPhase::complete;
        if (remaining_ <= 0.0) finish_front();
        break;
      }
      speed_ = ramp.exit_mm_per_s;
      finish_front();
      if (hold_ == HoldPhase::decelerating && speed_ <= 0.0) hold_ = HoldPhase::complete;
    } else {
      double distance = 0.0, speed = 0.0;
      ramp.at(dt_s, distance, speed);
      remaining_ = std::max(0.0, remaining_ - distance);
      speed_ = speed;
      run_s_ += dt_s;
      dt_s = 0.0;
    }
  }
  if (hold_ == HoldPhase::decelerating && blocks_.empty()) hold_ = HoldPhase::complete;
}

void GrblMotion::complete_all() {
  if (!blocks_.empty()) position_ = blocks_.back().end;
  blocks_.clear();
  speed_ = 0.0;
  remaining_ = 0.0;
}

double GrblMotion::time_to_event_s() const {
  if (blocks_.empty() || hold_ == HoldPhase::complete)
    return std::numeric_limits<double>::infinity();
  if (blocks_.front().timed) return hold_ == HoldPhase::decelerating ? 0.0 : remaining_;
  return front_ramp().duration_s();
}

cam::Point3 GrblMotion::position() const {
  if (!moving()) return position_;
  const MotionBlock& b = blocks_.front();
  const double s = b.length_mm > 0.0 ? 1.0 - remaining_ / b.length_mm : 1.0;
  return {b.start.x + s * (b.end.x - b.start.x), b.start.y + s * (b.end.y - b.start.y),
          b.start.z + s * (b.end.z - b.start.z)};
}

}  // namespace basso::sim
