// Dry-run outputs: the JSON report, the carved-stock preview and the error-map PNG.

#include <nlohmann/json.hpp>

#include "basso/cam/simulate/dry_run_output.h"
#include "basso/core/png_file.h"
#include "basso/core/shaded_preview.h"

namespace basso::cam {

Result<void> write_png(const RgbImage& image, const std::string& path) {
  if (image.rows <= 0 || image.cols <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.rows) * image.cols * 3)
    return fail(ErrorCode::invalid_argument,
                "image is empty or its pixel buffer has the wrong size", path);
  const PngImage png{image.cols, image.rows, 3, 8, {image.pixels.begin(), image.pixels.end()}};
  return basso::write_png(png, path);
}

Result<void> write_carved_preview(const Heightfield& stock, const std::string& path) {
  auto r = write_shaded_preview(stock, path);
  if (!r) return std::unexpected(r.error());
  return {};
}

std::string dry_run_report_json(const DryRunReport& r) {
  using nlohmann::json;
  json j;
  j["stock"] = {{"rows", r.stock.rows},
                {"cols", r.stock.cols},
                {"pitch_mm", r.stock.pitch_mm},
                {"origin_x_mm", r.stock.origin_x_mm},
                {"origin_y_mm", r.stock.origin_y_mm}};
  json operations = json::array();
  for (const DryRunOperation& op : r.operations)
    operations.push_back({{"name", op.name},
                          {"tool_number", op.tool_number},
                          {"tool", op.tool},
                          {"moves", op.moves}});
  j["operations"] = std::move(operations);
  j["removed_volume_mm3"] = r.removed_volume_mm3;
  j["moves"] = {{"total", r.moves},
                {"rapid", r.rapid_moves},
                {"feed", r.feed_moves},
                {"arc", r.arc_moves},
                {"segments", r.segments}};
  j["length_mm"] = {{"cutting", r.cutting_length_mm}, {"rapid", r.rapid_length_mm}};
  j["time_s"] = {{"planned", r.time.planned_s},     {"feed_only", r.time.feed_only_s},
                 {"rapid", r.time.rapid_s},         {"dwell", r.time.dwell_s},
                 {"planner_blocks", r.time.blocks}, {"pauses", r.time.pauses}};
  if (r.target) {
    const TargetComparison& t = *r.target;
    j["target"] = {{"max_gouge_mm", t.max_gouge_mm},
                   {"max_gouge_at_mm", {t.max_gouge_at.x, t.max_gouge_at.y, t.max_gouge_at.z}},
                   {"residual_mean_mm", t.residual_mean_mm},
                   {"residual_p95_mm", t.residual_p95_mm},
                   {"residual_max_mm", t.residual_max_mm},
                   {"within_tolerance_share", t.within_tolerance_share},
                   {"tolerance_mm", t.tolerance_mm},
                   {"samples", t.samples}};
  } else {
    j["target"] = nullptr;
  }
  j["warning_counts"] = {{"rapid_into_material", r.rapid_into_material_count},
                         {"deep_plunge", r.deep_plunge_count},
                         {"outside_travel", r.outside_travel_count}};
  json warnings = json::array();
  for (const DryRunWarning& w : r.warnings)
    warnings.push_back({{"kind", std::string(to_string(w.kind))},
                        {"line", w.source_line},
                        {"depth_mm", w.depth_mm},
                        {"at_mm", {w.at.x, w.at.y, w.at.z}},
                        {"message", w.message}});
  j["warnings"] = std::move(warnings);
  return j.dump(2) + "\n";
}

}  // namespace basso::cam
