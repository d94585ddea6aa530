// The program stage of LibraryPipeline: line checks and the planned run time.
#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/simulate/machine_profile.h"
#include "basso/cam/simulate/run_time_planner.h"
#include "basso/protocol/stream_program.h"
#include "pipeline_stages.h"

namespace basso::server {

using nlohmann::json;

Result<std::pair<std::int64_t, double>> program_stage(const GenerationRequest& request,
                                                      const std::string& program, json& report,
                                                      std::vector<std::string>& warnings) {
  // The streamer's own preparation: every line must fit GRBL's 80-byte line buffer.
  auto prepared = protocol::prepare_program(program, "program.nc");
  if (!prepared) return std::unexpected(prepared.error());
  const auto lines = static_cast<std::int64_t>(prepared->lines.size());
  if (lines == 0) return fail(ErrorCode::bad_format, "the program has no G-code lines", "program.nc");
  cam::ReaderOptions reader;
  reader.dialect = request.machine && request.machine->dialect == "linuxcnc" ? cam::GcodeDialect::rs274
                                                                             : cam::GcodeDialect::grbl;
  reader.file = "program.nc";
  auto toolpath = cam::read_gcode(program, reader);
  if (!toolpath) return std::unexpected(toolpath.error());
  cam::MachineProfile profile;
  if (request.machine && !request.machine->time_profile_file.empty()) {
    auto loaded = cam::load_machine_profile(request.machine->time_profile_file);
    if (!loaded) return std::unexpected(loaded.error());
    profile = *loaded;
  }
  auto estimate = cam::estimate_run_time(*toolpath, profile);
  if (!estimate) return std::unexpected(estimate.error());
  if (estimate->pauses > 0)
    warnings.push_back("the program has " + std::to_string(estimate->pauses) +
                       " M0/M1 pauses: the operator must resume each one");
  report["program"] = {{"lines", lines}, {"bytes", prepared->wire_bytes()}, {"moves", toolpath->move_count()}};
  report["run_time"] = {{"profile", profile.name},
                        {"planned_seconds", estimate->planned_s},
                        {"feed_only_seconds", estimate->feed_only_s},
                        {"rapid_seconds", estimate->rapid_s},
                        {"length_mm", estimate->length_mm}};
  return std::pair{lines, estimate->planned_s};
}

}  // namespace basso::server
