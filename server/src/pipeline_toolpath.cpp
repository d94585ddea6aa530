// The toolpath and dry-run stages of LibraryPipeline (cam's job spec, planner, writer, dry run).
#include <chrono>
#include <cstdio>

#include "basso/cam/simulate/dry_run.h"
#include "basso/cam/simulate/dry_run_output.h"
#include "basso/cam/gcode/gcode_writer.h"
#include "basso/server/durable_file.h"
#include "basso/cam/toolpath_summary.h"
#include "basso/core/heightmap_io.h"
#include "pipeline_stages.h"

namespace basso::server {

namespace {
// A length for a message: "1", "0.25", "0.013" (at most 3 decimals, no trailing zeros).
std::string mm_text(double mm) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", mm);
  std::string t = text;
  while (t.back() == '0') t.pop_back();
  if (t.back() == '.') t.pop_back();
  return t;
}
}  // namespace

using nlohmann::json;

std::string cam_spec_text(const json& spec) {
  json cam = spec;
  for (const char* key : {"bas_relief", "mesh_relief", "machine", "name", "dry_run", "input_kind"}) cam.erase(key);
  return cam.dump();
}

Result<cam::ToolLibrary> daemon_tool_library(const std::filesystem::path& tools_file) {
  return cam::load_tool_library(tools_file.empty() ? cam::default_tool_library_path() : tools_file.string());
}

Result<PlannedProgram> toolpath_stage(const GenerationRequest& request, const Heightfield& relief,
                                      const json& spec, std::vector<StageTiming>& timings) {
  using clock = std::chrono::steady_clock;
  auto library = daemon_tool_library(request.tools_file);
  if (!library) return std::unexpected(library.error());
  auto job = cam::parse_job_spec(cam_spec_text(spec), *library, "spec");
  if (!job) return std::unexpected(job.error());
  job->cancel = request.cancel;
  auto t0 = clock::now();
  auto toolpath = cam::plan_job(relief, *job);
  if (!toolpath) return std::unexpected(toolpath.error());
  auto t1 = clock::now();
  timings.push_back({"toolpath", std::chrono::duration<double>(t1 - t0).count()});
  if (request.cancel.cancelled()) return fail(ErrorCode::cancelled, "cancelled after planning");
  auto gcode = cam::write_gcode(*toolpath, cam::gcode_options(*job));
  if (!gcode) return std::unexpected(gcode.error());
  timings.push_back({"gcode", std::chrono::duration<double>(clock::now() - t1).count()});
  return PlannedProgram{std::move(*gcode), std::move(*toolpath), std::move(*job)};
}

Result<void> dry_run_stage(const GenerationRequest& request, const PlannedProgram& planned,
                           const Heightfield& relief, json& report, std::vector<std::string>& warnings) {
  const cam::JobSpec& job = planned.job;
  if (planned.toolpath.operations.empty()) return fail(ErrorCode::impossible_job, "the toolpath has no operations");
  // The target relief in program coordinates, placed as plan_job placed it.
  Heightfield target = relief;
  const double stock_w = job.stock_width_mm > 0 ? job.stock_width_mm : job.relief_x_mm + relief.width_mm();
  const double stock_h = job.stock_height_mm > 0 ? job.stock_height_mm : job.relief_y_mm + relief.height_mm();
  const double shift_x = job.xy_origin == cam::XyOrigin::center ? -stock_w / 2 : 0.0;
  const double shift_y = job.xy_origin == cam::XyOrigin::center ? -stock_h / 2 : 0.0;
  target.origin_x_mm = job.relief_x_mm + shift_x;
  target.origin_y_mm = job.relief_y_mm + shift_y;
  for (float& z : target.heights) z -= static_cast<float>(job.relief_top_offset_mm);
  const HeightRange range = height_range(target);
  cam::DryRunOptions o;
  o.stock.size_x_mm = stock_w;
  o.stock.size_y_mm = stock_h;
  o.stock.thickness_mm = job.stock_thickness_mm > 0 ? job.stock_thickness_mm : -range.min + 5.0;
  o.stock.origin_x_mm = shift_x;
  o.stock.origin_y_mm = shift_y;
  o.stock.top_z_mm = job.z_origin == cam::ZOrigin::table ? o.stock.thickness_mm : 0.0;
  o.use_target_grid = true;
  o.cancel = request.cancel;  // the dry run polls it every few thousand segments per band
  // Each operation carves with its own tool (a rough flat, then a finishing ball, ...).
  auto result = cam::dry_run(planned.toolpath, o, &target);
  if (!result) return std::unexpected(result.error());
  const auto dir = request.out_dir;
  using Temps = std::vector<std::filesystem::path>;
  if (auto ok = write_durably(
          {dir / "carved.png"},
          [&](const Temps& t) { return cam::write_carved_preview(result->stock, t[0].string()); });
      !ok)
    return std::unexpected(ok.error());
  // The carved stock's heights, for the web page's 3D view (GET /api/jobs/{id}/3d/carved).
  if (auto ok = write_durably(
          {dir / "carved-stock.png", dir / "carved-stock.json"},
          [&](const Temps& t) { return save_heightmap(result->stock, t[0].string()); });
      !ok)
    return std::unexpected(ok.error());
  auto map = cam::error_map_image(result->stock, target, o.tolerance_mm);
  if (!map) return std::unexpected(map.error());
  if (auto ok = write_durably({dir / "error-map.png"},
                              [&](const Temps& t) { return cam::write_png(*map, t[0].string()); });
      !ok)
    return std::unexpected(ok.error());
  report["dry_run"] = json::parse(cam::dry_run_report_json(*result), nullptr, false);
  // The program as planned (the dry run's time_s.planned is its machine time).
  const auto sum = cam::summarize(planned.toolpath);
  report["toolpath"] = {{"moves", sum.moves},
                        {"cutting_length_mm", sum.cutting_length_mm},
                        {"rapid_length_mm", sum.rapid_length_mm},
                        {"retracts", sum.retracts},
                        {"feed_time_s", sum.feed_time_s}};
  json tools = json::array();
  for (const auto& op : result->operations) tools.push_back(op.tool);
  report["dry_run_tools"] = std::move(tools);  // per operation, in program order
  if (result->rapid_into_material_count > 0)
    warnings.push_back(std::to_string(result->rapid_into_material_count) + " rapid moves touch material");
  if (result->deep_plunge_count > 0)
    warnings.push_back(std::to_string(result->deep_plunge_count) + " feed plunges deeper than " +
                       mm_text(o.plunge_limit_mm) + " mm");
  if (result->target && result->target->max_gouge_mm > o.tolerance_mm)
    warnings.push_back("the dry run gouges the relief by up to " + mm_text(result->target->max_gouge_mm) + " mm");
  return {};
}

}  // namespace basso::server
