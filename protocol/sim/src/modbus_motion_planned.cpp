// The planned motion model (modbus_motion.h): cam's G-code interpreter (GRBL 1.1 dialect) checks
// and interprets each line, cam's MotionPlanner (GRBL's planner: acceleration, junction
// deviation, look-ahead) times it. A line's duration is how much it moves the planned end of
// everything pushed so far (planned_end_s after − before), so the durations add up exactly to
// the planner's total for the program, while each line's share is the look-ahead estimate.
#include <algorithm>

#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/simulate/run_time_planner.h"
#include "modbus_motion.h"

namespace basso::sim {
namespace {

class PlannedMotion final : public LineMotion {
 public:
  explicit PlannedMotion(const cam::MachineProfile& profile)
      : interpreter_(reader_options()), planner_(profile) {}

  LineOutcome execute(std::string_view line, int line_number) override {
    auto moves = interpreter_.execute_line(line, line_number);
    if (!moves) {
      LineOutcome failed;
      failed.ok = false;
      failed.error_code = static_cast<std::uint16_t>(std::max(1, interpreter_.last_grbl_error()));
      return failed;
    }
    const double before_s = planner_.planned_end_s();
    for (const auto& move : *moves) planner_.push(move);
    (void)planner_.take_final();  // the timeline is kept by planned_end_s; blocks not needed
    LineOutcome outcome;
    outcome.duration_s = std::max(0.0, planner_.planned_end_s() - before_s);
    const auto& state = interpreter_.state();
    outcome.end_mm = {state.position.x, state.position.y, state.position.z};
    outcome.feed_mm_per_min = state.feed_mm_per_min;
    return outcome;
  }

  void reset() override {
    interpreter_.reset(/*keep_position=*/true);
    planner_.flush();
    (void)planner_.take_final();
  }

 private:
  static cam::ReaderOptions reader_options() {
    cam::ReaderOptions options;
    options.dialect = cam::GcodeDialect::grbl;
    return options;
  }

  cam::GcodeInterpreter interpreter_;
  cam::MotionPlanner planner_;
};

}  // namespace

std::unique_ptr<LineMotion> make_planned_motion(double max_rate_mm_per_min,
                                                double accel_mm_per_s2) {
  cam::MachineProfile profile;
  profile.name = "modbus-sim";
  profile.max_rate_mm_per_min = {max_rate_mm_per_min, max_rate_mm_per_min, max_rate_mm_per_min};
  profile.accel_mm_per_s2 = {accel_mm_per_s2, accel_mm_per_s2, accel_mm_per_s2};
  return std::make_unique<PlannedMotion>(profile);
}

}  // namespace basso::sim
