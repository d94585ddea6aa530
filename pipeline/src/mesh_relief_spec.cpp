// The "mesh_relief" section of a job document (docs/api.md): kinds bas and high 1:1 onto
// MeshReliefOptions, kinds sunken-lines and sunken onto MeshSunkenSpec with the names and
// defaults of `basso relief MODEL --kind sunken-lines|sunken`.
#include <algorithm>
#include <span>
#include <string_view>

#include "basso/base/json_fields.h"
#include "basso/core/zbuffer.h"
#include "relief_spec.h"

namespace basso::pipeline {

std::string_view to_string(MeshSunkenKind kind) {
  return kind == MeshSunkenKind::lines ? "sunken-lines" : "sunken";
}

namespace detail {

using nlohmann::json;

namespace {

void add(std::vector<Error>& problems, const std::string& field, std::string message,
         ErrorCode code = ErrorCode::invalid_spec) {
  add_problem(problems, "mesh_relief", field, std::move(message), code);
}

// The keys of one family of kinds only.
constexpr std::string_view kReliefOnly[] = {"method", "sf", "lambda", "smoothing", "beta", "a"};
constexpr std::string_view kSunkenOnly[] = {"crease_deg",       "suggestive_threshold",
                                            "smoothing_passes", "stroke_width_px",
                                            "contours",         "creases",
                                            "suggestive"};

bool one_of(std::string_view key, std::span<const std::string_view> keys) {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

// kind, method, view, up: the named choices of the section.
void read_choice(const std::string& key, const std::string& v, MeshReliefOptions& o,
                 std::optional<MeshSunkenKind>& sunken, std::vector<Error>& problems) {
  if (key == "kind") {
    if (v == "bas" || v == "high")
      o.kind = v == "bas" ? MeshReliefKind::bas : MeshReliefKind::high;
    else if (v == "sunken-lines" || v == "sunken")
      sunken = v == "sunken" ? MeshSunkenKind::smooth : MeshSunkenKind::lines;
    else
      add(problems, key, "must be bas, high, sunken-lines or sunken");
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

// The line keys of the sunken kinds onto `lines` (their types; ranges are validate's).
void read_line_key(const std::string& key, const json& value, MeshLineOptions& lines,
                   std::vector<Error>& problems) {
  if (key == "contours" || key == "creases" || key == "suggestive") {
    if (!value.is_boolean()) return add(problems, key, "must be true or false");
    (key == "contours"  ? lines.contours
     : key == "creases" ? lines.creases
                        : lines.suggestive) = value.get<bool>();
  } else if (key == "smoothing_passes") {
    if (!value.is_number_integer()) return add(problems, key, "must be a whole number");
    const auto n = value.get<long long>();
    if (n < 0 || n > 1000) return add(problems, key, "must be in [0, 1000]");
    lines.smoothing_passes = static_cast<int>(n);
  } else if (!value.is_number()) {
    add(problems, key, "must be a number");
  } else {
    (key == "crease_deg"             ? lines.crease_angle_deg
     : key == "suggestive_threshold" ? lines.suggestive_threshold
                                     : lines.stroke_width_px) = value.get<double>();
  }
}

// validate(MeshLineOptions)'s field → the section's key.
std::string key_of(const std::string& field) {
  return field == "crease_angle_deg" ? "crease_deg" : field;
}

// The sunken spec from the section's shared keys (read onto `o`) and its own.
std::optional<MeshSunkenSpec> sunken_spec(const json& section, const MeshReliefOptions& o,
                                          MeshSunkenKind kind, std::vector<Error>& problems) {
  MeshSunkenSpec s{.kind = kind};
  if (section.contains("depth_mm")) s.depth_mm = o.depth_mm;
  s.lines.view = o.view;
  s.lines.up = o.up;
  s.lines.width_mm = o.width_mm;
  s.lines.height_mm = o.height_mm;
  s.lines.pitch_mm = o.pitch_mm;
  const std::size_t before = problems.size();
  for (const auto& [key, value] : section.items())
    if (one_of(key, kReliefOnly))
      add(problems, key, "applies to kind bas or high only, not " + std::string(to_string(kind)));
    else if (one_of(key, kSunkenOnly))
      read_line_key(key, value, s.lines, problems);
  if (!(s.depth_mm > 0 && s.depth_mm <= 1000))
    add(problems, "depth_mm", "must be in (0, 1000] mm", ErrorCode::invalid_argument);
  if (problems.size() > before) return std::nullopt;
  if (auto v = validate(s.lines); !v) {
    std::string message = v.error().message;  // core's words start with its field's name
    if (message.starts_with(v.error().field + " ")) message.erase(0, v.error().field.size() + 1);
    add(problems, key_of(v.error().field), std::move(message), v.error().code);
    return std::nullopt;
  }
  return s;
}

}  // namespace

std::optional<MeshReliefSection> read_mesh_relief_spec(const json& doc,
                                                       std::vector<Error>& problems) {
  MeshReliefSection out;
  MeshReliefOptions& o = out.options;
  auto section = doc.find("mesh_relief");
  if (section == doc.end()) return out;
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
  std::optional<MeshSunkenKind> sunken;
  std::vector<std::string_view> known(std::begin(kSunkenOnly), std::end(kSunkenOnly));
  for (const auto& [name, target] : numbers) {
    json_fields::read_number(*section, name, "mesh_relief", *target, problems);
    known.emplace_back(name);
  }
  for (const char* key : {"kind", "method", "view", "up"}) {
    std::string value;
    if (json_fields::read_string(*section, key, "mesh_relief", value, problems))
      read_choice(key, value, o, sunken, problems);
    known.emplace_back(key);
  }
  json_fields::unknown_keys(*section, "mesh_relief", known, problems,
                            "unknown mesh relief option (see docs/api.md)");
  if (!(o.clean.weld_tolerance >= 0 && o.clean.weld_tolerance <= 1e-2))
    add(problems, "weld_tolerance", "must be in [0, 0.01]");
  if (problems.size() > before) return std::nullopt;
  if (sunken) {
    out.sunken = sunken_spec(*section, o, *sunken, problems);
    if (!out.sunken) return std::nullopt;
    return out;
  }
  for (const auto& [key, value] : section->items())
    if (one_of(key, kSunkenOnly)) add(problems, key, "applies to kind sunken-lines or sunken only");
  if (problems.size() > before) return std::nullopt;
  if (auto v = validate(o); !v) {
    add(problems, v.error().field, v.error().message, v.error().code);
    return std::nullopt;
  }
  return out;
}

}  // namespace detail
}  // namespace basso::pipeline
