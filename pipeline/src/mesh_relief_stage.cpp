#include <chrono>
#include <filesystem>

#include "basso/core/mesh_io.h"
#include "basso/pipeline/stages.h"
#include "mesh_sunken.h"

namespace basso::pipeline {

Result<MeshReliefStage> mesh_relief_stage(const MeshReliefInput& input,
                                          const StageControl& control) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  if (control.progress) control.progress(0.0, "relief");
  auto mesh = load_mesh(input.model, input.load);
  if (!mesh) return std::unexpected(mesh.error());
  auto clean = clean_mesh(*mesh, std::filesystem::path(input.model).filename().string(),
                          input.options.clean);
  if (!clean) return std::unexpected(clean.error());
  const auto t1 = clock::now();
  auto seconds = [](clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  if (input.sunken) {
    MeshSunkenReport report;
    auto relief = detail::make_mesh_sunken(clean->mesh, *input.sunken, input.max_megapixels,
                                           control.cancel, report);
    if (!relief) return std::unexpected(relief.error());
    if (control.progress) control.progress(1.0, "relief");
    return MeshReliefStage{std::move(*relief), clean->report, seconds(t0, t1),
                           seconds(t1, clock::now()), std::move(report)};
  }
  MeshReliefOptions options = input.options;
  options.max_megasamples = input.max_megapixels;
  options.cancel = control.cancel;
  auto relief = make_mesh_relief(clean->mesh, options);
  if (!relief) return std::unexpected(relief.error());
  if (control.progress) control.progress(1.0, "relief");
  return MeshReliefStage{std::move(*relief), clean->report, seconds(t0, t1),
                         seconds(t1, clock::now()), std::nullopt};
}

}  // namespace basso::pipeline
