#include "basso/cam/gcode/grbl_check.h"

#include "basso/base/grbl_codes.h"

namespace basso::cam {

GrblCheckResult check_grbl(std::string_view program, std::size_t max_rejections) {
  ReaderOptions options;
  options.dialect = GcodeDialect::grbl;
  GcodeInterpreter interpreter(options);
  GrblCheckResult result;
  std::size_t pos = 0;
  while (pos < program.size()) {
    auto end = program.find('\n', pos);
    if (end == std::string_view::npos) end = program.size();
    const std::string_view line = program.substr(pos, end - pos);
    pos = end + 1;
    ++result.lines;
    const auto first = line.find_first_not_of(" \t");
    if (first != std::string_view::npos && line[first] == '$') continue;
    auto moves = interpreter.execute_line(line, result.lines);
    if (moves) {
      result.moves += moves->size();
      continue;
    }
    ++result.rejected;
    if (max_rejections == 0 || result.rejections.size() < max_rejections) {
      const int number = interpreter.last_grbl_error();
      result.rejections.push_back({result.lines, moves.error().column, number,
                                   moves.error().message,
                                   std::string(grbl::error_message(number))});
    }
  }
  return result;
}

}  // namespace basso::cam
