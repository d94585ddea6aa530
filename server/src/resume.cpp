#include "basso/server/resume.h"

#include <limits>

#include "basso/cam/gcode/resume_preamble.h"

namespace basso::server {

Result<ResumePlan> plan_resume(std::string_view program, std::int64_t from_line,
                               const MachineConfig& machine, double spindle_dwell_s) {
  if (from_line < 1 || from_line > std::numeric_limits<int>::max())
    return fail(ErrorCode::invalid_argument,
                "from_line " + std::to_string(from_line) + " is outside the program");
  cam::ResumeOptions options;
  options.dialect =
      machine.dialect == "linuxcnc" ? cam::GcodeDialect::linuxcnc : cam::GcodeDialect::grbl;
  options.safe_z_mm = machine.safe_z_mm;
  options.spindle_dwell_s = spindle_dwell_s;
  auto preamble = cam::resume_preamble(program, static_cast<int>(from_line), options);
  if (!preamble) return std::unexpected(preamble.error());
  ResumePlan plan;
  plan.from_line = from_line;
  for (const auto& line : preamble->lines) plan.text += line + "\n";
  plan.preamble_lines = static_cast<int>(preamble->lines.size());
  std::int64_t line = 1;
  for (std::size_t start = 0; start < program.size(); ++line) {
    auto end = program.find('\n', start);
    if (end == std::string_view::npos) end = program.size();
    std::string_view text = program.substr(start, end - start);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    if (line >= from_line) {
      plan.text += text;
      plan.text += '\n';
    }
    start = end + 1;
  }
  return plan;
}

}  // namespace basso::server
