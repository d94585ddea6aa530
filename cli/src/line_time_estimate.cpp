#include "line_time_estimate.h"

#include <map>

#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/simulate/run_time_planner.h"

namespace basso::cli {

void estimate_line_times(protocol::StreamProgram& program, const cam::MachineProfile& profile) {
  cam::GcodeInterpreter interpreter(cam::ReaderOptions{.dialect = cam::GcodeDialect::grbl});
  cam::MotionPlanner planner(profile);
  std::map<int, double> seconds_by_line;
  auto collect = [&] {
    for (const auto& b : planner.take_final()) seconds_by_line[b.source_line] += b.duration_s;
  };
  for (const auto& line : program.lines) {
    auto moves = interpreter.execute_line(line.text, static_cast<int>(line.source_line));
    if (!moves) continue;
    for (const auto& m : *moves) planner.push(m);
    collect();
  }
  planner.flush();
  collect();
  for (auto& line : program.lines)
    line.estimated_seconds = seconds_by_line[static_cast<int>(line.source_line)];
}

}  // namespace basso::cli
