// read_gcode / read_gcode_file: whole programs through the incremental interpreter, split into
// operations at tool changes (M6, and basso's GRBL manual change: a "(tool change: T<n> ...)"
// comment followed by M0) and spindle changes.

#include <cctype>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>

#include "basso/base/file_io.h"
#include "basso/cam/gcode/gcode_interpreter.h"

namespace basso::cam {
namespace {

constexpr std::uintmax_t kMaxFileBytes = 512ull << 20;

// The T number of basso's manual tool-change comment on this line — "(tool change: T2 ball3)" or
// "; tool change: T2" (gcode_writer.cpp writes the first before the M0 of a GRBL program) — or
// nullopt. Case and spaces as the lexer allows: "( Tool Change : t2 )" counts too.
std::optional<int> manual_tool_change(std::string_view line) {
  std::string squeezed;  // the comment text, lower case, without spaces
  bool in_comment = false;
  for (char c : line) {
    if (!in_comment && (c == '(' || c == ';'))
      in_comment = true, squeezed += '(';
    else if (in_comment && c == ')')
      in_comment = false;
    else if (in_comment && !std::isspace(static_cast<unsigned char>(c)))
      squeezed += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  constexpr std::string_view kKey = "(toolchange:t";
  const auto at = squeezed.find(kKey);
  if (at == std::string::npos) return std::nullopt;
  int n = 0, digits = 0;
  for (std::size_t i = at + kKey.size();
       i < squeezed.size() && std::isdigit(static_cast<unsigned char>(squeezed[i])) && digits < 6;
       ++i, ++digits)
    n = n * 10 + (squeezed[i] - '0');
  if (digits == 0 || n <= 0) return std::nullopt;
  return n;
}

struct Builder {
  Toolpath toolpath;
  int last_tool_changes = -1;
  int manual_tool = 0;     // tool of the last manual change (0 = none, or an M6 came later)
  int manual_changes = 0;  // manual changes so far
  int last_manual_changes = 0;
  int seen_tool_changes = 0;   // M6 count the manual tool was set against
  std::optional<int> pending;  // a tool-change comment waiting for its M0
  SpindleState last_spindle = SpindleState::off;
  double last_rpm = -1.0;
  bool any_rapid_z = false;
  double max_rapid_z = 0.0;

  void settings(const ModalState& s) {
    if (s.tool_changes != seen_tool_changes)
      manual_tool = 0, seen_tool_changes = s.tool_changes;  // M6 wins
    const int tool = manual_tool > 0 ? manual_tool : s.tool_number;
    const bool changed = toolpath.operations.empty() || s.tool_changes != last_tool_changes ||
                         manual_changes != last_manual_changes || s.spindle != last_spindle ||
                         (s.spindle != SpindleState::off && s.spindle_rpm != last_rpm);
    if (!changed) return;
    if (toolpath.operations.empty() || !toolpath.operations.back().moves.empty())
      toolpath.operations.emplace_back();
    Operation& op = toolpath.operations.back();
    op.tool_number = tool > 0 ? tool : 1;
    op.name =
        s.tool_changes > 0 || manual_changes > 0 ? "T" + std::to_string(op.tool_number) : "program";
    op.tool.name = "T" + std::to_string(op.tool_number);
    op.spindle_rpm = s.spindle == SpindleState::off ? 0.0 : s.spindle_rpm;
    op.spindle_clockwise = s.spindle != SpindleState::ccw;
    last_tool_changes = s.tool_changes;
    last_manual_changes = manual_changes;
    last_spindle = s.spindle;
    last_rpm = s.spindle_rpm;
  }
  // Adds a line's moves. A pause after a tool-change comment ends the operation: the moves after
  // it belong to the commented tool. Any other motion first cancels the comment.
  void add(const std::vector<Move>& moves, const ModalState& s) {
    for (const Move& m : moves) {
      toolpath.operations.back().moves.push_back(m);
      if (m.kind == MoveKind::pause && pending) {
        manual_tool = *pending, ++manual_changes, pending.reset();
        settings(s);
        continue;
      }
      if (m.kind != MoveKind::dwell && m.kind != MoveKind::pause) pending.reset();
      if (m.kind == MoveKind::rapid || m.kind == MoveKind::home) {
        if (!any_rapid_z || m.end.z > max_rapid_z) max_rapid_z = m.end.z;
        any_rapid_z = true;
      }
    }
  }
};

}  // namespace

Result<Toolpath> read_gcode(std::string_view text, const ReaderOptions& options) {
  GcodeInterpreter interpreter(options);
  Builder builder;
  builder.settings(interpreter.state());
  int line_number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    auto end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    ++line_number;
    const std::string_view line = text.substr(pos, end - pos);
    auto moves = interpreter.execute_line(line, line_number);
    if (!moves) return std::unexpected(moves.error());
    if (auto tool = manual_tool_change(line)) builder.pending = tool;
    builder.settings(interpreter.state());
    builder.add(*moves, interpreter.state());
    pos = end + 1;
  }
  // Drop a trailing empty operation left by a final spindle/tool change.
  auto& ops = builder.toolpath.operations;
  while (ops.size() > 1 && ops.back().moves.empty()) ops.pop_back();
  builder.toolpath.safe_z_mm =
      builder.any_rapid_z && builder.max_rapid_z > 0 ? builder.max_rapid_z : 5.0;
  return std::move(builder.toolpath);
}

Result<Toolpath> read_gcode_file(const std::filesystem::path& path, ReaderOptions options) {
  auto text = read_whole_file(path, "G-code file", kMaxFileBytes);
  if (!text) return std::unexpected(text.error());
  if (options.file.empty()) options.file = path.string();
  return read_gcode(*text, options);
}

}  // namespace basso::cam
