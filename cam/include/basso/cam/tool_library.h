#pragma once
// The tool library: named router bits with their default feeds, read from a JSON file such as
// config/tools.json. Jobs reference its tools by name or give a tool inline (docs/job-spec.md).
//
//   { "tools": [ { "name": "ball3", "kind": "ball", "diameter_mm": 3.0, "feed_mm_per_min": 1500,
//                  "plunge_mm_per_min": 400, "spindle_rpm": 18000, "stepover_mm": 0.5 }, ... ] }

#include <string>
#include <string_view>
#include <vector>

#include "basso/base/error.h"
#include "basso/cam/tool.h"

namespace basso::cam {

struct ToolLibrary {
  std::vector<Tool> tools;  // names unique, every tool valid

  // The tool called `name`, or nullptr.
  const Tool* find(std::string_view name) const;
  // "ball3, flat6, ..." — for "unknown tool" messages.
  std::string names() const;
};

// Parses library JSON. Every problem is reported at once in one invalid_spec Error whose message
// has one line per problem ("tools[2].diameter_mm must be a number > 0"); `source` names the file
// in the error. When `problems` is given it receives the problems one by one as well.
Result<ToolLibrary> parse_tool_library(std::string_view json, const std::string& source = {},
                                       std::vector<Error>* problems = nullptr);
// Reads and parses a library file (file_not_found / file_unreadable / invalid_spec).
Result<ToolLibrary> load_tool_library(const std::string& path);
// $BASSO_TOOLS if set, else ./config/tools.json if it exists, else /etc/basso/tools.json.
std::string default_tool_library_path();

}  // namespace basso::cam
