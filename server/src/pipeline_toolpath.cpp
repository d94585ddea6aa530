// The dry-run artifacts of LibraryPipeline, and the daemon's tool library.
#include "basso/cam/simulate/dry_run_output.h"
#include "pipeline_stages.h"

namespace basso::server {

using nlohmann::json;

Result<cam::ToolLibrary> daemon_tool_library(const std::filesystem::path& tools_file) {
  return cam::load_tool_library(tools_file.empty() ? cam::default_tool_library_path() : tools_file.string());
}

Result<void> write_dry_run_files(const pipeline::DryRunStage& dry_run, const std::filesystem::path& dir,
                                 json& report) {
  const auto& result = dry_run.report;
  if (auto ok = cam::write_carved_preview(result.stock, (dir / "carved.png").string()); !ok)
    return std::unexpected(ok.error());
  auto map = cam::error_map_image(result.stock, dry_run.target, dry_run.options.tolerance_mm);
  if (!map) return std::unexpected(map.error());
  if (auto ok = cam::write_png(*map, (dir / "error-map.png").string()); !ok) return std::unexpected(ok.error());
  report["dry_run"] = json::parse(cam::dry_run_report_json(result), nullptr, false);
  json tools = json::array();
  for (const auto& op : result.operations) tools.push_back(op.tool);
  report["dry_run_tools"] = std::move(tools);  // per operation, in program order
  return {};
}

}  // namespace basso::server
