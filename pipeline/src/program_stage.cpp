#include "basso/pipeline/stages.h"

namespace basso::pipeline {

Result<ProgramStage> program_stage(std::string_view program, cam::GcodeDialect dialect,
                                   const cam::MachineProfile& profile, const std::string& file) {
  ProgramStage out;
  cam::ReaderOptions reader;
  reader.dialect = dialect;
  reader.file = file;
  auto toolpath = cam::read_gcode(program, reader);
  if (!toolpath) return std::unexpected(toolpath.error());
  out.toolpath = std::move(*toolpath);
  auto estimate = cam::estimate_run_time(out.toolpath, profile);
  if (!estimate) return std::unexpected(estimate.error());
  out.estimate = *estimate;
  if (estimate->pauses > 0)
    out.warnings.push_back("the program has " + std::to_string(estimate->pauses) +
                           " M0/M1 pauses: the operator must resume each one");
  return out;
}

}  // namespace basso::pipeline
