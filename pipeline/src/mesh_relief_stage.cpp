#include <chrono>
#include <filesystem>

#include "basso/core/mesh_io.h"
#include "basso/pipeline/stages.h"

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
  MeshReliefOptions options = input.options;
  options.max_megasamples = input.max_megapixels;
  options.cancel = control.cancel;
  auto relief = make_mesh_relief(clean->mesh, options);
  if (!relief) return std::unexpected(relief.error());
  if (control.progress) control.progress(1.0, "relief");
  return MeshReliefStage{std::move(*relief), clean->report,
                         std::chrono::duration<double>(t1 - t0).count(),
                         std::chrono::duration<double>(clock::now() - t1).count()};
}

}  // namespace basso::pipeline
