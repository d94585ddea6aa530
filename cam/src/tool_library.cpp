#include "basso/cam/tool_library.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "basso/base/file_io.h"
#include "tool_json.h"

namespace basso::cam {

const Tool* ToolLibrary::find(std::string_view name) const {
  for (const auto& t : tools)
    if (t.name == name) return &t;
  return nullptr;
}

std::string ToolLibrary::names() const {
  std::string out;
  for (const auto& t : tools) out += (out.empty() ? "" : ", ") + t.name;
  return out;
}

using detail::add_problem;

Result<ToolLibrary> parse_tool_library(std::string_view json, const std::string& source,
                                       std::vector<Error>* problems_out) {
  nlohmann::json doc = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded())
    return fail(ErrorCode::parse_error, "tool library is not valid JSON", source);
  std::vector<Error> problems;
  ToolLibrary library;
  if (!doc.is_object() || !doc.contains("tools") || !doc["tools"].is_array()) {
    add_problem(problems, "tools", "must be an array of tool objects");
  } else {
    std::set<std::string> seen;
    const auto& arr = doc["tools"];
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const std::string path = "tools[" + std::to_string(i) + "]";
      Tool tool = detail::tool_from_json(arr[i], path, Tool{}, problems);
      if (arr[i].is_object() && tool.name.empty())
        add_problem(problems, path + ".name", "is required");
      if (!tool.name.empty() && !seen.insert(tool.name).second)
        add_problem(problems, path + ".name", "'" + tool.name + "' is used by an earlier tool");
      library.tools.push_back(std::move(tool));
    }
  }
  if (problems_out) *problems_out = problems;
  if (!problems.empty()) return std::unexpected(detail::combine(problems, source, "tool library"));
  return library;
}

Result<ToolLibrary> load_tool_library(const std::string& path) {
  auto text = read_whole_file(path, "tool library");
  if (!text) return std::unexpected(text.error());
  return parse_tool_library(*text, path);
}

std::string default_tool_library_path() {
  if (const char* env = std::getenv("BASSO_TOOLS"); env && *env) return env;
  std::error_code ec;
  if (std::filesystem::exists("config/tools.json", ec)) return "config/tools.json";
  return "/etc/basso/tools.json";
}

}  // namespace basso::cam
