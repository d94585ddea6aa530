// The dry-run artifacts of LibraryPipeline, and the daemon's tool library.
#include "basso/base/file_io.h"
#include "basso/cam/simulate/dry_run_output.h"
#include "basso/cam/toolpath_summary.h"
#include "basso/core/heightmap_io.h"
#include "pipeline_stages.h"

namespace basso::server {

using nlohmann::json;

Result<cam::ToolLibrary> daemon_tool_library(const std::filesystem::path& tools_file) {
  return cam::load_tool_library(tools_file.empty() ? cam::default_tool_library_path()
                                                   : tools_file.string());
}

Result<void> write_dry_run_files(const pipeline::DryRunStage& dry_run, const cam::Toolpath& planned,
                                 const std::filesystem::path& dir, json& report) {
  using Temps = std::vector<std::filesystem::path>;
  const auto& result = dry_run.report;
  if (auto ok = write_durably(
          {dir / "carved.png"},
          [&](const Temps& t) { return cam::write_carved_preview(result.stock, t[0].string()); });
      !ok)
    return std::unexpected(ok.error());
  // The carved stock's heights, for the web page's 3D view (GET /api/jobs/{id}/3d/carved).
  if (auto ok = write_durably(
          {dir / "carved-stock.png", dir / "carved-stock.json"},
          [&](const Temps& t) { return save_heightmap(result.stock, t[0].string()); });
      !ok)
    return std::unexpected(ok.error());
  auto map = cam::error_map_image(result.stock, dry_run.target, dry_run.options.tolerance_mm);
  if (!map) return std::unexpected(map.error());
  if (auto ok = write_durably({dir / "error-map.png"},
                              [&](const Temps& t) { return cam::write_png(*map, t[0].string()); });
      !ok)
    return std::unexpected(ok.error());
  report["dry_run"] = json::parse(cam::dry_run_report_json(result), nullptr, false);
  // The program as planned (the dry run's time_s.planned is its machine time).
  const auto sum = cam::summarize(planned);
  report["toolpath"] = {{"moves", sum.moves},
                        {"cutting_length_mm", sum.cutting_length_mm},
                        {"rapid_length_mm", sum.rapid_length_mm},
                        {"retracts", sum.retracts},
                        {"feed_time_s", sum.feed_time_s}};
  json tools = json::array();
  for (const auto& op : result.operations) tools.push_back(op.tool);
  report["dry_run_tools"] = std::move(tools);  // per operation, in program order
  return {};
}

}  // namespace basso::server
