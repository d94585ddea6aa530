// The relief stage: job spec "relief" section, picture → bas relief → relief artifacts.
#include <atomic>
#include <functional>
#include <thread>

#include "basso/cam/relief_tool.h"
#include "basso/core/heightmap_io.h"
#include "basso/core/image_io.h"
#include "basso/core/shaded_preview.h"
#include "basso/core/stl_export.h"
#include "basso/server/durable_file.h"
#include "pipeline_stages.h"

namespace basso::server {

using nlohmann::json;

namespace {

Error spec_error(const std::string& field, std::string message) {
  Error e{ErrorCode::invalid_spec, std::move(message)};
  e.field = "bas_relief." + field;
  return e;
}

struct FinishingBall {
  std::string name;        // the finishing operation's tool, "" when none
  double radius_mm = 0.0;  // its ball tip, 0 when it has none or tool_aware is false
};

// The job's finishing operation's tool (cam/relief_tool.h), for the tool-aware relief.
Result<FinishingBall> finishing_ball_radius(const GenerationRequest& request,
                                            const ReliefSpec& spec) {
  if (!spec.tool_aware) return FinishingBall{};
  auto library = daemon_tool_library(request.tools_file);
  if (!library) return std::unexpected(library.error());
  auto job = cam::parse_job_spec(spec.cam_spec, *library, "spec");
  if (!job) return std::unexpected(job.error());
  const cam::OperationSpec* finish = cam::finishing_operation(*job);
  if (finish == nullptr) return FinishingBall{};
  return FinishingBall{finish->tool.name, cam::ball_tip_radius_mm(finish->tool).value_or(0.0)};
}

}  // namespace

Result<ReliefSpec> parse_relief_spec(const json& spec) {
  ReliefSpec out;
  out.cam_spec = cam_spec_text(spec);
  if (!spec.contains("bas_relief")) return out;
  const json& r = spec["bas_relief"];
  if (!r.is_object()) {
    Error e{ErrorCode::invalid_spec, "must be an object"};
    e.field = "bas_relief";
    return std::unexpected(e);
  }
  BasReliefOptions& o = out.options;
  struct Number {
    const char* key;
    double* out;
  };
  double width = 0, height = 0;
  const Number numbers[] = {{"alpha_ratio", &o.alpha_ratio},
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
                            {"tool_radius_mm", &o.tool_radius_mm}};
  for (auto it = r.begin(); it != r.end(); ++it) {
    const std::string& key = it.key();
    bool known = false;
    for (const auto& n : numbers)
      if (key == n.key) {
        known = true;
        if (!it->is_number()) return std::unexpected(spec_error(key, "must be a number"));
        *n.out = it->get<double>();
      }
    if (key == "invert" || key == "bilateral" || key == "boost_weak_gradients" ||
        key == "tool_aware") {
      known = true;
      if (!it->is_boolean()) return std::unexpected(spec_error(key, "must be true or false"));
      bool& flag = key == "invert"       ? o.invert
                   : key == "bilateral"  ? o.bilateral
                   : key == "tool_aware" ? out.tool_aware
                                         : o.boost_weak_gradients;
      flag = it->get<bool>();
    }
    if (key == "scaling") {
      known = true;
      const std::string m = it->is_string() ? it->get<std::string>() : "";
      if (m == "robust")
        o.scaling = DepthScaling::robust;
      else if (m == "min_max")
        o.scaling = DepthScaling::min_max;
      else
        return std::unexpected(spec_error(key, "must be robust or min_max"));
    }
    if (key == "mode") {
      known = true;
      const std::string m = it->is_string() ? it->get<std::string>() : "";
      if (m == "gradient") o.mode = ReliefMode::gradient;
      else if (m == "linear") o.mode = ReliefMode::linear;
      else if (m == "depth") o.mode = ReliefMode::depth;
      else return std::unexpected(spec_error(key, "must be gradient, linear or depth"));
    }
    if (!known) return std::unexpected(spec_error(key, "unknown relief option (see docs/api.md)"));
  }
  if (width > 0 && height > 0) return std::unexpected(spec_error("height_mm", "give width_mm or height_mm, not both"));
  if (width < 0 || height < 0) return std::unexpected(spec_error(width < 0 ? "width_mm" : "height_mm", "must be > 0"));
  if (height > 0) out.grid = GridRequest{.width_mm = 0, .height_mm = height, .pitch_mm = out.grid.pitch_mm};
  else if (width > 0) out.grid.width_mm = width;
  BasReliefOptions probe = o;
  probe.pitch_mm = out.grid.pitch_mm;
  if (auto v = validate(probe); !v) {
    Error e = v.error();
    e.field = "bas_relief." + e.field;
    return std::unexpected(e);
  }
  return out;
}

Result<Heightfield> relief_stage(const GenerationRequest& request, const ReliefSpec& spec, json& report,
                                 std::vector<StageTiming>& timings) {
  StageClock clock(timings);
  ImageLoadOptions load{.max_megapixels = request.limits.max_megapixels};
  auto picture = load_gray_image(request.input.string(), load);
  if (!picture) return std::unexpected(picture.error());
  GridRequest grid_request = spec.grid;
  grid_request.max_megasamples = request.limits.max_megapixels;
  auto grid = grid_for_picture(picture->rows, picture->cols, grid_request);
  if (!grid) return std::unexpected(grid.error());
  BasReliefOptions options = spec.options;
  options.pitch_mm = grid->pitch_mm;
  auto tool = finishing_ball_radius(request, spec);
  if (!tool) return std::unexpected(tool.error());
  if (tool->radius_mm > 0 && options.tool_radius_mm == 0) options.tool_radius_mm = tool->radius_mm;
  if (request.job.input_kind == InputKind::heightmap) options.mode = ReliefMode::depth;
  auto samples = resample(*picture, grid->rows, grid->cols);
  if (!samples) return std::unexpected(samples.error());
  clock.lap("decode");
  options.cancel = request.cancel;
  auto relief = make_bas_relief(*samples, options);
  if (!relief) return std::unexpected(relief.error());
  clock.lap("relief");
  const HeightRange range = height_range(*relief);
  report["relief"] = {{"rows", relief->rows},
                      {"cols", relief->cols},
                      {"pitch_mm", relief->pitch_mm},
                      {"width_mm", relief->width_mm()},
                      {"height_mm", relief->height_mm()},
                      {"z_min_mm", range.min},
                      {"z_max_mm", range.max},
                      {"picture", {{"rows", picture->rows}, {"cols", picture->cols}}},
                      {"tool_radius_mm", options.tool_radius_mm},
                      {"finishing_tool", tool->name}};
  return relief;
}

Result<void> write_relief_files(const Heightfield& relief, const std::filesystem::path& dir,
                                const CancelToken& cancel) {
  auto stopped = [&] { return fail(ErrorCode::cancelled, "cancelled while writing the relief files"); };
  using Temps = std::vector<std::filesystem::path>;
  // relief.stl is made on its first GET (make_relief_stl); one from an earlier run is stale.
  std::error_code ec;
  std::filesystem::remove(dir / "relief.stl", ec);
  // The heightmap's sidecar follows its PNG's name: relief.part.png -> relief.part.json.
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
  // A name no other request uses: this thread's id and a counter.
  static std::atomic<unsigned long long> serial{0};
  const fs::path tmp =
      job_dir / ("relief.stl.tmp-" + std::to_string(serial.fetch_add(1)) + "-" +
                 std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id())));
  if (auto ok = write_stl(*relief, tmp.string()); !ok) {
    fs::remove(tmp, ec);
    return std::unexpected(ok.error());
  }
  fs::rename(tmp, stl, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return fail(ErrorCode::io_error, "cannot move the STL into place: " + ec.message(),
                stl.string());
  }
  return {};
}

}  // namespace basso::server
