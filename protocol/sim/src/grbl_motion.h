#pragma once
// Private: the simulated GRBL controller's motion — GRBL 1.1's planner (grbl/planner.c) and the
// velocity profiles of its step segment generator (grbl/stepper.c, st_prep_buffer), computed in
// continuous machine time (no time step: every ramp is solved in closed form).
//
// Model, as GRBL:
//  - Blocks: cam's MotionPlanner splits each move into GRBL's blocks (one per line; arcs into
//    mc_arc's chords; zero-length moves dropped) and gives each its acceleration along its
//    direction (the per-axis limits). G4 and M0 become timed blocks at rest (dwell_s, 0 s).
//  - Planning (planner.c plan_compute_profile_nominal_speed, planner_recalculate): nominal speed =
//    programmed feed × feed override, capped by the axes' max rate along the block (rapids: that
//    rate × rapid override), at least MINIMUM_FEED_RATE; max entry speed = min(junction speed by
//    junction deviation, this and the previous block's nominal); a block entering an empty buffer
//    starts from rest. Reverse pass from a stop at the end of the buffer, forward pass from the
//    running block's actual speed over its remaining length. Replanned on every new block, every
//    override change (GRBL: plan_update_velocity_profile_parameters + plan_cycle_reinitialize),
//    on resume and when a block completes.
//  - Execution: the running block follows a ramp from its current speed: accelerate to its nominal
//    speed (or decelerate to it after an override reduction, RAMP_DECEL_OVERRIDE), cruise,
//    decelerate to the next block's planned entry; all at the block's acceleration. Speed carries
//    over between blocks.
//  - Feed hold (`!`, STEP_CONTROL_EXECUTE_HOLD): decelerate along the path at each block's
//    acceleration to a stop — v^2/(2a) of distance and v/a of time on one block — then the hold is
//    complete (Hold:0). A hold with nothing moving is complete at once. `~` resumes only a
//    complete hold; the remainder of the block replans from rest. Dwells do not run while held
//    (GRBL's suspend loop blocks delay_sec).

#include <array>
#include <cstddef>
#include <deque>
#include <limits>

#include "basso/cam/simulate/machine_profile.h"
#include "basso/cam/simulate/run_time_planner.h"
#include "basso/cam/toolpath.h"

namespace basso::sim {

enum class HoldPhase { none, decelerating, complete };

// One block of the buffer. Geometry is fixed at push; nominal and entry are set by planning.
struct MotionBlock {
  int source_line = 0;
  bool rapid = false;  // G0/G28: rapid override, not feed override
  bool timed = false;  // G4 / M0: dwell_s at rest, no motion
  double dwell_s = 0.0;
  cam::Point3 start, end;  // mm
  double length_mm = 0.0;
  double accel_mm_per_s2 = 0.0;      // along the block (axis limits)
  double rapid_mm_per_s = 0.0;       // axes' max rate along the block (GRBL rapid_rate)
  double programmed_mm_per_s = 0.0;  // F (rapids: rapid_mm_per_s), before overrides
  double max_junction_sq = 0.0;      // junction limit with the block before, (mm/s)^2
  double nominal_mm_per_s = 0.0;     // planned: with overrides
  double entry_sq = 0.0;             // planned entry speed squared (running block: unused)
};

// A velocity profile over a stretch of path: up to three phases of constant acceleration.
struct Ramp {
  struct Phase {
    double duration_s = 0.0, v0_mm_per_s = 0.0, accel_mm_per_s2 = 0.0;  // accel signed
  };
  std::array<Phase, 3> phases{};
  int count = 0;
  double exit_mm_per_s = 0.0;  // speed at the end of the last phase
  bool stops_inside = false;   // a hold ramp that reaches zero before the block ends

  double duration_s() const;
  double distance_mm() const;
  // Distance travelled and speed t_s seconds into the ramp (t_s clamped to [0, duration]).
  void at(double t_s, double& distance_mm, double& speed_mm_per_s) const;
};

// The ramp from speed v over length L (mm) to exit speed e at acceleration a, cruising at most at
// n (mm/s, mm/s^2). v > n decelerates to n first (override reduction); when the block is too short
// to reach e the ramp decelerates (or accelerates) all the way and exits at the speed it reaches.
// hold: decelerate to zero (stops_inside when v^2/(2a) <= L).
Ramp plan_ramp(double v, double L, double n, double e, double a, bool hold);

class GrblMotion {
 public:
  GrblMotion(const cam::MachineProfile& profile, cam::Point3 position);

  // Appends the blocks of one move of the IR and replans.
  void push(const cam::Move& move);
  // Percent: feed 10..200, rapid 25/50/100 (clamped by the caller). Replans at once.
  void set_overrides(int feed_percent, int rapid_percent);
  void feed_hold();
  bool resume();  // true when a complete hold was resumed
  // Runs dt_s seconds of machine time.
  void advance(double dt_s);
  // Instant machine: every buffered block done now.
  void complete_all();

  // Machine seconds until something changes: the running block ends, a hold completes or a dwell
  // ends; infinity when nothing will (empty, hold complete).
  double time_to_event_s() const;
  HoldPhase hold() const { return hold_; }
  int blocks() const { return static_cast<int>(blocks_.size()); }
  bool moving() const;  // a motion block is running (or decelerating into a hold)
  cam::Point3 position() const;
  double speed_mm_per_s() const { return speed_; }
  double run_s() const { return run_s_; }  // machine time spent running (not held, not idle)

 private:
  void plan();
  Ramp front_ramp() const;
  void finish_front();
  double nominal_of(const MotionBlock& b) const;

  cam::MachineProfile profile_;
  cam::MotionPlanner splitter_;     // geometry only (lines, arc chords, per-block acceleration)
  std::deque<MotionBlock> blocks_;  // oldest (running) first
  double remaining_ = 0.0;          // running block: mm left (timed block: s left)
  double speed_ = 0.0;              // mm/s now
  double run_s_ = 0.0;
  HoldPhase hold_ = HoldPhase::none;
  cam::Point3 position_;  // end of the last finished block
  std::array<double, 3> prev_unit_{};
  int feed_percent_ = 100, rapid_percent_ = 100;
};

}  // namespace basso::sim
