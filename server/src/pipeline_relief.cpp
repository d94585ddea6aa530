// The relief artifacts of LibraryPipeline: report["relief"] and the relief files.
#include "basso/core/heightmap_io.h"
#include "basso/core/shaded_preview.h"
#include "basso/core/stl_export.h"
#include "pipeline_stages.h"

namespace basso::server {

using nlohmann::json;

json relief_report(const pipeline::ReliefStage& stage) {
  const Heightfield& relief = stage.relief;
  const HeightRange range = height_range(relief);
  return {{"rows", relief.rows},          {"cols", relief.cols},
          {"pitch_mm", relief.pitch_mm},  {"width_mm", relief.width_mm()},
          {"height_mm", relief.height_mm()}, {"z_min_mm", range.min},
          {"z_max_mm", range.max},
          {"picture", {{"rows", stage.picture_rows}, {"cols", stage.picture_cols}}}};
}

Result<void> write_relief_files(const Heightfield& relief, const std::filesystem::path& dir,
                                const CancelToken& cancel) {
  auto stopped = [&] { return fail(ErrorCode::cancelled, "cancelled while writing the relief files"); };
  if (auto ok = save_heightmap(relief, (dir / "relief.png").string()); !ok) return std::unexpected(ok.error());
  if (cancel.cancelled()) return stopped();
  if (auto ok = write_stl(relief, (dir / "relief.stl").string()); !ok) return std::unexpected(ok.error());
  if (cancel.cancelled()) return stopped();
  if (auto ok = write_shaded_preview(relief, (dir / "preview.png").string()); !ok)
    return std::unexpected(ok.error());
  return {};
}

}  // namespace basso::server
