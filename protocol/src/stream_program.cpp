#include "basso/protocol/stream_program.h"

#include <cctype>
#include <fstream>
#include <numeric>
#include <sstream>

#include "basso/base/file_io.h"

namespace basso::protocol {

std::uint64_t StreamProgram::wire_bytes() const {
  std::uint64_t total = 0;
  for (const auto& l : lines) total += l.text.size() + 1;
  return total;
}

double StreamProgram::estimated_seconds() const {
  return std::accumulate(lines.begin(), lines.end(), 0.0,
                         [](double s, const ProgramLine& l) { return s + l.estimated_seconds; });
}

std::string clean_gcode_line(std::string_view raw) {
  std::string out;
  out.reserve(raw.size());
  bool in_paren = false;
  for (char c : raw) {
    if (in_paren) {
      if (c == ')') in_paren = false;
      continue;
    }
    if (c == '(') {
      in_paren = true;
    } else if (c == ';') {
      break;
    } else if (!std::isspace(static_cast<unsigned char>(c))) {
      out.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
    }
  }
  return out;
}

Result<StreamProgram> prepare_program(std::string_view text, std::string name,
                                      std::size_t max_line_bytes) {
  StreamProgram program;
  program.name = std::move(name);
  std::size_t line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    ++line_number;
    std::string cleaned = clean_gcode_line(text.substr(start, end - start));
    start = end + 1;
    if (cleaned.empty()) continue;
    if (cleaned.size() + 1 > max_line_bytes) {
      return fail(ErrorCode::too_large,
                  "line is " + std::to_string(cleaned.size() + 1) +
                      " bytes after removing comments "
                      "and spaces; the controller takes at most " +
                      std::to_string(max_line_bytes) + " — split it",
                  program.name, static_cast<int>(line_number));
    }
    program.lines.push_back({line_number, std::move(cleaned), 0.0});
  }
  return program;
}

Result<StreamProgram> load_program_file(const std::filesystem::path& path,
                                        std::size_t max_line_bytes) {
  auto text = read_whole_file(path, "G-code file");
  if (!text) return std::unexpected(text.error());
  return prepare_program(*text, path.string(), max_line_bytes);
}

}  // namespace basso::protocol
