#include "relief_spec.h"

#include "basso/base/json_fields.h"

namespace basso::pipeline::detail {

using nlohmann::json;

namespace {

void add(std::vector<Error>& problems, const std::string& field, std::string message,
         ErrorCode code = ErrorCode::invalid_spec) {
  add_problem(problems, "bas_relief", field, std::move(message), code);
}

Result<DepthScaling> scaling_from(const json& value) {
  const std::string m = value.is_string() ? value.get<std::string>() : "";
  if (m == "robust") return DepthScaling::robust;
  if (m == "min_max") return DepthScaling::min_max;
  return fail(ErrorCode::invalid_spec, "must be robust or min_max");
}

Result<ReliefMode> mode_from(const json& value) {
  const std::string m = value.is_string() ? value.get<std::string>() : "";
  if (m == "gradient") return ReliefMode::gradient;
  if (m == "linear") return ReliefMode::linear;
  if (m == "depth") return ReliefMode::depth;
  return fail(ErrorCode::invalid_spec, "must be gradient, linear or depth");
}

}  // namespace

std::optional<ReliefSpec> read_relief_spec(const json& doc, std::vector<Error>& problems) {
  ReliefSpec out;
  auto section = doc.find("bas_relief");
  if (section == doc.end()) return out;
  if (!section->is_object()) {
    add(problems, "", "must be an object");
    return std::nullopt;
  }
  const std::size_t before = problems.size();
  BasReliefOptions& o = out.options;
  double width = 0, height = 0;
  const std::pair<const char*, double*> numbers[] = {
      {"alpha_ratio", &o.alpha_ratio},
      {"beta", &o.beta},
      {"noise_threshold", &o.noise_threshold},
      {"sigma_px", &o.sigma_px},
      {"lambda", &o.lambda},
      {"gamma", &o.gamma},
      {"depth_mm", &o.depth_mm},
      {"silhouette_threshold", &o.silhouette_threshold},
      {"bilateral_sigma_space_px", &o.bilateral_sigma_space_px},
      {"bilateral_sigma_gray", &o.bilateral_sigma_gray},
      {"pitch_mm", &out.grid.pitch_mm},
      {"width_mm", &width},
      {"height_mm", &height},
      {"tail_percent", &o.tail_percent},
      {"presmooth_sigma_px", &o.presmooth_sigma_px},
      {"noise_floor_factor", &o.noise_floor_factor},
      {"tool_radius_mm", &o.tool_radius_mm},
      {"base_gain", &o.base_gain},
      {"base_sigma_px", &o.base_sigma_px}};
  const std::pair<const char*, bool*> flags[] = {{"invert", &o.invert},
                                                 {"bilateral", &o.bilateral},
                                                 {"boost_weak_gradients", &o.boost_weak_gradients},
                                                 {"tool_aware", &out.tool_aware},
                                                 {"edge_presmooth", &o.edge_presmooth}};
  std::vector<std::string_view> known = {"scaling", "mode"};
  for (const auto& [name, target] : numbers) {
    json_fields::read_number(*section, name, "bas_relief", *target, problems);
    known.emplace_back(name);
  }
  for (const auto& [name, target] : flags) {
    json_fields::read_bool(*section, name, "bas_relief", *target, problems);
    known.emplace_back(name);
  }
  if (auto it = section->find("scaling"); it != section->end()) {
    if (auto m = scaling_from(*it))
      o.scaling = *m;
    else
      add(problems, "scaling", m.error().message);
  }
  if (auto it = section->find("mode"); it != section->end()) {
    if (auto m = mode_from(*it))
      o.mode = *m;
    else
      add(problems, "mode", m.error().message);
  }
  json_fields::unknown_keys(*section, "bas_relief", known, problems,
                            "unknown relief option (see docs/api.md)");
  if (width > 0 && height > 0) add(problems, "height_mm", "give width_mm or height_mm, not both");
  if (width < 0 || height < 0) add(problems, width < 0 ? "width_mm" : "height_mm", "must be > 0");
  if (problems.size() > before) return std::nullopt;
  if (height > 0)
    out.grid = GridRequest{.width_mm = 0, .height_mm = height, .pitch_mm = out.grid.pitch_mm};
  else if (width > 0)
    out.grid.width_mm = width;
  BasReliefOptions probe = o;
  probe.pitch_mm = out.grid.pitch_mm;
  if (auto v = validate(probe); !v) {
    add(problems, v.error().field, v.error().message, v.error().code);
    return std::nullopt;
  }
  return out;
}

void add_problem(std::vector<Error>& problems, std::string_view section, const std::string& field,
                 std::string message, ErrorCode code) {
  Error e{code, std::move(message)};
  e.field = std::string(section) + (field.empty() ? std::string() : "." + field);
  problems.push_back(std::move(e));
}

}  // namespace basso::pipeline::detail
