// The "mesh_relief" section of a job document, 1:1 onto MeshReliefOptions (docs/api.md).
#include "basso/core/zbuffer.h"
#include "relief_spec.h"

namespace basso::pipeline::detail {

using nlohmann::json;

namespace {

void add(std::vector<Error>& problems, const std::string& field, std::string message,
         ErrorCode code = ErrorCode::invalid_spec) {
  add_problem(problems, "mesh_relief", field, std::move(message), code);
}

// kind, method, view, up: the named choices of the section.
void read_choice(const std::string& key, const std::string& v, MeshReliefOptions& o,
                 std::vector<Error>& problems) {
  if (key == "kind") {
    if (v == "bas" || v == "high")
      o.kind = v == "bas" ? MeshReliefKind::bas : MeshReliefKind::high;
    else
      add(problems, key, "must be bas or high");
  } else if (key == "method") {
    if (v == "unsharp" || v == "gradient")
      o.method = v == "unsharp" ? MeshReliefMethod::unsharp : MeshReliefMethod::gradient;
    else
      add(problems, key, "must be unsharp or gradient");
  } else if (auto d = parse_view_direction(v, key.c_str())) {
    (key == "view" ? o.view : o.up.emplace()) = *d;
  } else {
    add(problems, key, d.error().message);
  }
}

}  // namespace

std::optional<MeshReliefOptions> read_mesh_relief_spec(const json& doc,
                                                       std::vector<Error>& problems) {
  MeshReliefOptions o;
  auto section = doc.find("mesh_relief");
  if (section == doc.end()) return o;
  if (!section->is_object()) {
    add(problems, "", "must be an object");
    return std::nullopt;
  }
  const std::size_t before = problems.size();
  const std::pair<const char*, double*> numbers[] = {{"width_mm", &o.width_mm},
                                                     {"height_mm", &o.height_mm},
                                                     {"pitch_mm", &o.pitch_mm},
                                                     {"depth_mm", &o.depth_mm},
                                                     {"sf", &o.sf},
                                                     {"lambda", &o.lambda},
                                                     {"smoothing", &o.smoothing},
                                                     {"beta", &o.beta},
                                                     {"a", &o.a},
                                                     {"weld_tolerance", &o.clean.weld_tolerance}};
  if (section->contains("height_mm") && !section->contains("width_mm")) o.width_mm = 0;
  for (const auto& [key, value] : section->items()) {
    bool known = false;
    for (const auto& [name, target] : numbers)
      if (key == name) {
        known = true;
        if (!value.is_number())
          add(problems, key, "must be a number");
        else
          *target = value.get<double>();
      }
    if (key == "kind" || key == "method" || key == "view" || key == "up") {
      known = true;
      if (!value.is_string())
        add(problems, key, "must be a string");
      else
        read_choice(key, value.get<std::string>(), o, problems);
    }
    if (!known) add(problems, key, "unknown mesh relief option (see docs/api.md)");
  }
  if (!(o.clean.weld_tolerance >= 0 && o.clean.weld_tolerance <= 1e-2))
    add(problems, "weld_tolerance", "must be in [0, 0.01]");
  if (problems.size() > before) return std::nullopt;
  if (auto v = validate(o); !v) {
    add(problems, v.error().field, v.error().message, v.error().code);
    return std::nullopt;
  }
  return o;
}

}  // namespace basso::pipeline::detail
