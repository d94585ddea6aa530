// The relief artifacts of LibraryPipeline: report["relief"] (and report["mesh"]), the relief
// files, and relief.stl made on demand.
#include <functional>

#include "basso/base/file_io.h"
#include "basso/core/heightmap_io.h"
#include "basso/core/shaded_preview.h"
#include "basso/core/stl_export.h"
#include "pipeline_stages.h"

namespace basso::server {

using nlohmann::json;

namespace {

json grid_report(const Heightfield& relief) {
  const HeightRange range = height_range(relief);
  return {{"rows", relief.rows},
          {"cols", relief.cols},
          {"pitch_mm", relief.pitch_mm},
          {"width_mm", relief.width_mm()},
          {"height_mm", relief.height_mm()},
          {"z_min_mm", range.min},
          {"z_max_mm", range.max}};
}

}  // namespace

json relief_report(const pipeline::ReliefStage& stage) {
  json r = grid_report(stage.relief);
  r["picture"] = {{"rows", stage.picture_rows}, {"cols", stage.picture_cols}};
  r["tool_radius_mm"] = stage.tool_radius_mm;
  r["finishing_tool"] = stage.finishing_tool;
  return r;
}

void mesh_relief_report(const pipeline::MeshReliefStage& stage, json& report) {
  const MeshReliefResult& relief = stage.relief;
  json r = grid_report(relief.field);
  r["depth_mm"] = relief.depth_mm;
  r["sf"] = relief.sf;
  r["model_depth_mm"] = relief.model_depth_mm;
  if (const auto& sunken = stage.sunken) {  // the sunken kinds: their drawing and energies
    r["kind"] = std::string(pipeline::to_string(sunken->kind));
    const auto& shown = sunken->shown;
    r["lines"] = {{"contour", shown[static_cast<int>(MeshLineKind::contour)]},
                  {"boundary", shown[static_cast<int>(MeshLineKind::boundary)]},
                  {"crease", shown[static_cast<int>(MeshLineKind::crease)]},
                  {"suggestive", shown[static_cast<int>(MeshLineKind::suggestive)]}};
    json energies = json::array();
    for (const SunkenEnergies& e : sunken->energies) energies.push_back(e.total);
    r["energies"] = std::move(energies);
  }
  report["relief"] = std::move(r);
  const MeshReport& m = stage.mesh;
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
                    {"cg_iterations", relief.cg_iterations}};
}

Result<void> write_relief_files(const Heightfield& relief, const std::filesystem::path& dir,
                                const CancelToken& cancel) {
  auto stopped = [&] {
    return fail(ErrorCode::cancelled, "cancelled while writing the relief files");
  };
  using Temps = std::vector<std::filesystem::path>;
  // relief.stl is made on its first GET (make_relief_stl); one from an earlier run is stale.
  std::error_code ec;
  std::filesystem::remove(dir / "relief.stl", ec);
  // The heightmap's sidecar follows its PNG's name: relief.<tag>.png -> relief.<tag>.json.
  if (auto ok =
          write_durably({dir / "relief.png", dir / "relief.json"},
                        [&](const Temps& t) { return save_heightmap(relief, t[0].string()); });
      !ok)
    return std::unexpected(ok.error());
  if (cancel.cancelled()) return stopped();
  if (auto ok = write_durably({dir / "preview.png"},
                              [&](const Temps& t) -> Result<void> {
                                if (auto w = write_shaded_preview(relief, t[0].string()); !w)
                                  return std::unexpected(w.error());
                                return {};
                              });
      !ok)
    return std::unexpected(ok.error());
  return {};
}

Result<void> make_relief_stl(const std::filesystem::path& job_dir) {
  namespace fs = std::filesystem;
  const fs::path stl = job_dir / "relief.stl";
  std::error_code ec;
  if (fs::exists(stl, ec)) return {};
  const fs::path png = job_dir / "relief.png";
  if (!fs::exists(png, ec) || !fs::exists(heightmap_sidecar_path(png.string()), ec))
    return fail(ErrorCode::file_not_found, "the job has no relief (yet)", png.string());
  auto relief = load_heightmap(png.string());
  if (!relief) return std::unexpected(relief.error());
  // Two GETs may make it at once: each writes its own temporary, the last rename wins.
  return write_durably({stl}, [&](const std::vector<fs::path>& t) -> Result<void> {
    if (auto w = write_stl(*relief, t[0].string()); !w) return std::unexpected(w.error());
    return {};
  });
}

}  // namespace basso::server
