#pragma once
// Acceleration-aware run-time planner, modelled on GRBL 1.1's planner (grbl/planner.c,
// motion_control.c). Used two ways:
//  - estimate_run_time(toolpath, profile): the planned machine time of a whole program, next to
//    the naive feed-only time (length / programmed feed) so users see why they differ;
//  - MotionPlanner: an incremental motion model (the simulated GRBL controller uses it): push
//    moves one at a time, take the blocks whose timing is final.
//
// Model (as GRBL):
//  - Every line is one block; arcs are split into chords by profile.arc_tolerance_mm exactly as
//    GRBL's mc_arc (segments = floor(0.5*|angle|*r / sqrt(tol*(2r - tol)))), helices spread the
//    linear axis over the chords. Zero-length moves are dropped.
//  - Per block: nominal speed = programmed feed (rapids: max rate), capped by the per-axis max
//    rates along the direction; acceleration = the per-axis limits along the direction.
//  - Junction speed (GRBL's junction deviation, planner.c): v^2 = a*delta*sin(theta/2) /
//    (1 - sin(theta/2)), theta = angle between the reversed previous and the next direction
//    (180 deg = straight on), a = the acceleration along the junction's unit vector; capped by
//    both blocks' nominal speeds. The first block after rest starts at 0.
//  - Look-ahead: at most profile.planner_blocks blocks are planned together; the last block in the
//    window must be able to stop. Backward then forward pass (reverse/forward planner); each block
//    runs a trapezoid (or triangle) profile entry -> nominal -> exit.
//  - Finality: when a push finds the window full (planner_blocks pending), the oldest pending
//    block becomes final, planned with the window as it stands (itself and planner_blocks - 1
//    newer blocks, the last one able to stop) — as in GRBL, where the running block's profile can
//    still change until it completes and a new block enters only when the running one is done.
//    flush() makes everything final. This equals GRBL while the sender keeps GRBL's buffer full
//    (the streaming case). A block's entry speed is its predecessor's exit speed.
//  - Dwells (G4) and pauses (M0/M1) flush first (the machine stops), then take dwell_s / 0 s.
//
// Time line: seconds from the first block's start. Blocks follow each other without gaps unless
// wait_until() puts one in (the controller ran dry).

#include <array>
#include <cstddef>
#include <deque>
#include <vector>

#include "basso/cam/simulate/machine_profile.h"
#include "basso/cam/toolpath.h"

namespace basso::cam {

struct PlannedBlock {
  std::size_t index = 0;           // 0-based block number since the planner was made
  int source_line = 0;             // Move::source_line of the move it came from
  std::size_t move_index = 0;      // 0-based number of the pushed move it came from
  bool last_of_move = true;        // the move's last block (arcs give several)
  MoveKind kind = MoveKind::feed;  // of the move (arc chords keep arc_cw/arc_ccw)
  Point3 start, end;               // mm
  double length_mm = 0.0;
  double nominal_mm_per_s = 0.0;  // cruise speed (feed or rapid, capped by the axes)
  double accel_mm_per_s2 = 0.0;   // acceleration along the block
  double entry_mm_per_s = 0.0;    // speed at the start (final once the block is final)
  double exit_mm_per_s = 0.0;     // speed at the end (= the next block's entry)
  double start_s = 0.0;           // time line: when the block starts, s
  double duration_s = 0.0;        // how long it takes, s (dwell: the dwell)

  double end_s() const { return start_s + duration_s; }
};

// Distance along the block travelled `t_s` seconds after its start (clamped to [0, length]), for
// a final block; and the point there. For status reports while a block runs.
double distance_at(const PlannedBlock& block, double t_s);
Point3 position_at(const PlannedBlock& block, double t_s);

class MotionPlanner {
 public:
  // The profile must be valid (validate()); start = position before the first move, mm.
  explicit MotionPlanner(MachineProfile profile, Point3 start = {});

  // Adds one move of the IR; returns how many blocks it became. May make older blocks final.
  std::size_t push(const Move& move);
  // End of program, or the stream ran dry: plans everything to a stop; all blocks become final.
  void flush();
  // The controller is idle until `time_s`: flush(), then the next block starts no earlier.
  void wait_until(double time_s);

  // Final blocks not yet taken, oldest first; take_final() hands them over and forgets them.
  const std::deque<PlannedBlock>& final_blocks() const { return final_; }
  std::vector<PlannedBlock> take_final();
  // Blocks still in the look-ahead window (timing not yet final), oldest first.
  std::size_t pending_blocks() const { return window_.size(); }
  // True when the window is full: the next push makes the oldest pending block final. A GRBL
  // model answers `ok` to that next line only once the oldest block in its buffer has run.
  bool window_full() const {
    return window_.size() >= static_cast<std::size_t>(profile_.planner_blocks);
  }

  // When the last final block ends, s (0 before any); and when everything pushed would end if
  // flushed now (tentative).
  double final_end_s() const { return final_end_s_; }
  double planned_end_s() const;
  Point3 position() const { return position_; }  // after the last pushed move
  const MachineProfile& profile() const { return profile_; }
  std::size_t blocks_pushed() const { return next_index_; }

 private:
  struct Limits {
    double nominal_mm_per_s = 0.0, accel_mm_per_s2 = 0.0, max_entry_sq = 0.0;
  };
  void add_line(const Move& move, const Point3& from, const Point3& to, bool last_of_move);
  void add_timed(const Move& move, double duration_s);
  void plan_window();
  void finalize_oldest();
  void finalize(PlannedBlock block, double exit_mm_per_s);

  MachineProfile profile_;
  Point3 position_;
  std::deque<PlannedBlock> window_;  // pending blocks; entry speeds tentative (the first is fixed)
  std::deque<double> max_entry_sq_;  // per pending block: max entry speed squared, (mm/s)^2
  std::deque<PlannedBlock> final_;
  std::array<double, 3> prev_unit_{};  // previous block's direction
  bool at_rest_ = true;                // no previous block to join (start, after flush/dwell)
  double prev_nominal_mm_per_s_ = 0.0;
  double final_exit_mm_per_s_ = 0.0;  // exit speed of the last finalized block
  double final_end_s_ = 0.0;
  double earliest_start_s_ = 0.0;
  std::size_t next_index_ = 0;
  std::size_t move_count_ = 0;
};

// GRBL limit_value_by_axis_maximum: the largest value along the unit vector `unit` that keeps
// every axis i within limits[i]; 1e38 (GRBL's SOME_LARGE_VALUE) when unit is zero.
double limit_by_axes(const std::array<double, 3>& limits, const std::array<double, 3>& unit);

// GRBL's junction speed limit (planner.c plan_buffer_line, the junction deviation model) between a
// block along prev_unit and the next along unit, (mm/s)^2: the minimum junction speed squared
// for a reversal, 1e38 straight on, else max(min^2, a_junction * $11 * sin(theta/2) / (1 -
// sin(theta/2))) with a_junction the profile's acceleration limited along the junction vector.
double max_junction_speed_sq(const std::array<double, 3>& prev_unit,
                             const std::array<double, 3>& unit, const MachineProfile& profile);

// Time of a trapezoid/triangle profile over length_mm from entry to exit speed, cruising at most
// at nominal, accelerating at accel (mm, mm/s, mm/s^2 -> s). Speeds are clamped so the profile
// is feasible.
double trapezoid_time_s(double length_mm, double entry_mm_per_s, double nominal_mm_per_s,
                        double exit_mm_per_s, double accel_mm_per_s2);

struct RunTimeEstimate {
  double planned_s = 0.0;    // with acceleration, junction speeds and look-ahead
  double feed_only_s = 0.0;  // sum of length / programmed feed (rapids at the max rate) + dwells
  double rapid_s = 0.0;      // planned time spent in rapids (G0, G28)
  double dwell_s = 0.0;      // G4 time (in both totals)
  double length_mm = 0.0;    // path length, all moves
  double rapid_length_mm = 0.0;
  std::size_t blocks = 0;  // planner blocks (arcs count their chords)
  std::size_t moves = 0;   // IR moves
  int pauses = 0;          // M0/M1 (not timed: they wait for the operator)
};

// Plans the whole toolpath from `start` (mm) with the profile (validated first).
Result<RunTimeEstimate> estimate_run_time(const Toolpath& toolpath, const MachineProfile& profile,
                                          Point3 start = {});

}  // namespace basso::cam
