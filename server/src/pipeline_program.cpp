// The program check of LibraryPipeline: the streamer's line checks and pipeline's program stage.
#include "basso/cam/simulate/machine_profile.h"
#include "basso/protocol/stream_program.h"
#include "pipeline_stages.h"

namespace basso::server {

Result<std::pair<std::int64_t, double>> check_program(const GenerationRequest& request,
                                                      const std::string& program,
                                                      nlohmann::json& report,
                                                      std::vector<std::string>& warnings) {
  // The streamer's own preparation: every line must fit GRBL's 80-byte line buffer.
  auto prepared = protocol::prepare_program(program, "program.nc");
  if (!prepared) return std::unexpected(prepared.error());
  const auto lines = static_cast<std::int64_t>(prepared->lines.size());
  if (lines == 0)
    return fail(ErrorCode::bad_format, "the program has no G-code lines", "program.nc");
  const auto dialect = request.machine && request.machine->dialect == "linuxcnc"
                           ? cam::GcodeDialect::linuxcnc
                           : cam::GcodeDialect::grbl;
  cam::MachineProfile profile;
  if (request.machine && !request.machine->time_profile_file.empty()) {
    auto loaded = cam::load_machine_profile(request.machine->time_profile_file);
    if (!loaded) return std::unexpected(loaded.error());
    profile = *loaded;
  }
  auto checked = pipeline::program_stage(program, dialect, profile, "program.nc");
  if (!checked) return std::unexpected(checked.error());
  warnings.insert(warnings.end(), checked->warnings.begin(), checked->warnings.end());
  const auto& estimate = checked->estimate;
  report["program"] = {{"lines", lines},
                       {"bytes", prepared->wire_bytes()},
                       {"moves", checked->toolpath.move_count()}};
  report["run_time"] = {{"profile", profile.name},
                        {"planned_seconds", estimate.planned_s},
                        {"feed_only_seconds", estimate.feed_only_s},
                        {"rapid_seconds", estimate.rapid_s},
                        {"length_mm", estimate.length_mm}};
  return std::pair{lines, estimate.planned_s};
}

}  // namespace basso::server
