#include "tool_json.h"

#include <cmath>
#include <string_view>

namespace basso::cam::detail {

Tool tool_from_json(const nlohmann::json& j, const std::string& path, const Tool& defaults,
                    std::vector<Error>& problems) {
  Tool tool = defaults;
  if (!j.is_object()) {
    add_problem(problems, path, "must be an object (a tool) or a library tool name");
    return tool;
  }
  unknown_keys(j, path,
               {"name", "kind", "diameter_mm", "corner_radius_mm", "included_angle_deg",
                "tip_diameter_mm", "taper_half_angle_deg", "flute_length_mm", "feed_mm_per_min",
                "plunge_mm_per_min", "spindle_rpm", "stepover_mm"},
               problems, "is not a tool field");
  read_string(j, "name", path, tool.name, problems);
  if (auto it = j.find("kind"); it != j.end()) {
    if (!it->is_string()) {
      add_problem(problems, path + ".kind", "must be a string");
    } else if (auto kind = tool_kind_from_string(it->get<std::string>())) {
      tool.kind = *kind;
    } else {
      add_problem(problems, path + ".kind", kind.error().message);
    }
  } else if (defaults.name.empty()) {
    add_problem(problems, path + ".kind", "is required (flat, ball, bull, vbit or tapered_ball)");
  }
  if (defaults.name.empty() && !j.contains("diameter_mm"))
    add_problem(problems, path + ".diameter_mm", "is required");
  read_number(j, "diameter_mm", path, tool.diameter_mm, problems);
  read_number(j, "corner_radius_mm", path, tool.corner_radius_mm, problems);
  read_number(j, "included_angle_deg", path, tool.included_angle_deg, problems);
  read_number(j, "tip_diameter_mm", path, tool.tip_diameter_mm, problems);
  read_number(j, "taper_half_angle_deg", path, tool.taper_half_angle_deg, problems);
  read_number(j, "flute_length_mm", path, tool.flute_length_mm, problems);
  read_number(j, "feed_mm_per_min", path, tool.feed_mm_per_min, problems);
  read_number(j, "plunge_mm_per_min", path, tool.plunge_mm_per_min, problems);
  read_number(j, "spindle_rpm", path, tool.spindle_rpm, problems);
  read_number(j, "stepover_mm", path, tool.stepover_mm, problems);
  for (auto& e : tool_problems(tool)) {
    const auto dot = e.field.rfind('.');
    add_problem(problems, path + e.field.substr(dot), std::move(e.message));
  }
  return tool;
}

}  // namespace basso::cam::detail
