#include <chrono>

#include "basso/cam/gcode/gcode_writer.h"
#include "basso/pipeline/stages.h"

namespace basso::pipeline {

Result<PlannedProgram> toolpath_stage(const Heightfield& relief, const cam::JobSpec& job_in,
                                      const StageControl& control) {
  using clock = std::chrono::steady_clock;
  cam::JobSpec job = job_in;
  job.cancel = control.cancel;
  const auto t0 = clock::now();
  cam::PlanProgress progress;
  if (control.progress)
    progress = [&](double f, std::size_t op) {
      control.progress(f,
                       op < job.operations.size() ? std::string_view(job.operations[op].name) : "");
    };
  auto toolpath = cam::plan_job(relief, job, progress);
  if (!toolpath) return std::unexpected(toolpath.error());
  const auto t1 = clock::now();
  if (control.cancel.cancelled()) return fail(ErrorCode::cancelled, "cancelled after planning");
  auto gcode = cam::write_gcode(*toolpath, cam::gcode_options(job));
  if (!gcode) return std::unexpected(gcode.error());
  return PlannedProgram{std::move(*toolpath), std::move(*gcode),
                        std::chrono::duration<double>(t1 - t0).count(),
                        std::chrono::duration<double>(clock::now() - t1).count()};
}

}  // namespace basso::pipeline
