// The relief stage of a mesh job: spec "mesh_relief" section, 3D model → relief by 3D unsharp
// masking (core mesh_relief.h) → the same Heightfield a picture job makes, so the toolpath, the
// dry run and the relief files follow unchanged.
#include "basso/core/mesh_io.h"
#include "basso/core/mesh_relief.h"
#include "pipeline_stages.h"

namespace basso::server {

using nlohmann::json;

namespace {

Error spec_error(const std::string& field, std::string message) {
  Error e{ErrorCode::invalid_spec, std::move(message)};
  e.field = "mesh_relief." + field;
  return e;
}

}  // namespace

Result<MeshReliefOptions> parse_mesh_relief_spec(const json& spec) {
  MeshReliefOptions o;
  if (!spec.contains("mesh_relief")) return o;
  const json& r = spec["mesh_relief"];
  if (!r.is_object()) {
    Error e{ErrorCode::invalid_spec, "must be an object"};
    e.field = "mesh_relief";
    return std::unexpected(e);
  }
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
  if (r.contains("height_mm") && !r.contains("width_mm")) o.width_mm = 0;
  for (auto it = r.begin(); it != r.end(); ++it) {
    const std::string& key = it.key();
    bool known = false;
    for (const auto& [name, out] : numbers)
      if (key == name) {
        known = true;
        if (!it->is_number()) return std::unexpected(spec_error(key, "must be a number"));
        *out = it->get<double>();
      }
    if (key == "kind" || key == "method" || key == "view" || key == "up") {
      known = true;
      if (!it->is_string()) return std::unexpected(spec_error(key, "must be a string"));
      const std::string v = it->get<std::string>();
      if (key == "kind") {
        if (v != "bas" && v != "high")
          return std::unexpected(spec_error(key, "must be bas or high"));
        o.kind = v == "bas" ? MeshReliefKind::bas : MeshReliefKind::high;
      } else if (key == "method") {
        if (v != "unsharp" && v != "gradient")
          return std::unexpected(spec_error(key, "must be unsharp or gradient"));
        o.method = v == "unsharp" ? MeshReliefMethod::unsharp : MeshReliefMethod::gradient;
      } else {
        auto d = parse_view_direction(v, key.c_str());
        if (!d) return std::unexpected(spec_error(key, d.error().message));
        (key == "view" ? o.view : o.up.emplace()) = *d;
      }
    }
    if (!known)
      return std::unexpected(spec_error(key, "unknown mesh relief option (see docs/api.md)"));
  }
  if (!(o.clean.weld_tolerance >= 0 && o.clean.weld_tolerance <= 1e-2))
    return std::unexpected(spec_error("weld_tolerance", "must be in [0, 0.01]"));
  if (auto v = validate(o); !v)
    return std::unexpected(spec_error(v.error().field, v.error().message));
  return o;
}

Result<Heightfield> mesh_relief_stage(const GenerationRequest& request,
                                      const MeshReliefOptions& spec, json& report,
                                      std::vector<StageTiming>& timings) {
  StageClock clock(timings);
  const std::string name = request.input.filename().string();
  const MeshLoadOptions load{.max_bytes = request.limits.max_mesh_bytes,
                             .max_triangles = request.limits.max_mesh_triangles};
  auto mesh = load_mesh(request.input.string(), load);
  if (!mesh) return std::unexpected(mesh.error());
  auto clean = clean_mesh(*mesh, name, spec.clean);
  if (!clean) return std::unexpected(clean.error());
  clock.lap("decode");
  MeshReliefOptions options = spec;
  options.max_megasamples = request.limits.max_megapixels;
  options.cancel = request.cancel;
  auto relief = make_mesh_relief(clean->mesh, options);
  if (!relief) return std::unexpected(relief.error());
  clock.lap("relief");
  const MeshReport& m = clean->report;
  const HeightRange range = height_range(relief->field);
  report["relief"] = {{"rows", relief->field.rows},
                      {"cols", relief->field.cols},
                      {"pitch_mm", relief->field.pitch_mm},
                      {"width_mm", relief->field.width_mm()},
                      {"height_mm", relief->field.height_mm()},
                      {"z_min_mm", range.min},
                      {"z_max_mm", range.max},
                      {"depth_mm", relief->depth_mm},
                      {"sf", relief->sf},
                      {"model_depth_mm", relief->model_depth_mm}};
  report["mesh"] = {{"triangles", m.triangles},
                    {"vertices", m.vertices},
                    {"input_triangles", m.input_triangles},
                    {"input_vertices", m.input_vertices},
                    {"welded_vertices", m.welded_vertices},
                    {"dropped_triangles", m.dropped_triangles},
                    {"boundary_loops", m.boundary_loops},
                    {"boundary_edges", m.boundary_edges},
                    {"non_manifold_edges", m.non_manifold_edges},
                    {"closed", m.closed()},
                    {"cg_iterations", relief->cg_iterations}};
  return std::move(relief->field);
}

}  // namespace basso::server
