// GET /api/jobs/{id}/3d/{relief|carved|toolpath}: the web page's 3D data (grid_data.h), made
// from the job's artifacts on request; the ETag follows the artifact it is made from.
#include <charconv>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/core/heightmap_io.h"
#include "basso/server/grid_data.h"
#include "http_api.h"

namespace basso::server {

namespace fs = std::filesystem;

namespace {

// The "max" query parameter: an integer in lo..hi, `fallback` when absent.
Result<int> max_parameter(const std::string& query, int lo, int hi, int fallback) {
  std::size_t pos = 0;
  while (pos < query.size()) {
    auto amp = query.find('&', pos);
    if (amp == std::string::npos) amp = query.size();
    const std::string item = query.substr(pos, amp - pos);
    pos = amp + 1;
    if (!item.starts_with("max=")) continue;
    int v = 0;
    const char* first = item.data() + 4;
    const char* last = item.data() + item.size();
    auto [p, ec] = std::from_chars(first, last, v);
    if (ec != std::errc{} || p != last || v < lo || v > hi) {
      Error e{ErrorCode::invalid_argument,
              "max must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi)};
      e.field = "max";
      return std::unexpected(e);
    }
    return v;
  }
  return fallback;
}

// "<size>-<mtime ns>" of an artifact, nullopt when it is not there.
std::optional<std::string> file_stamp(const fs::path& file) {
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (ec) return std::nullopt;
  const auto mtime = fs::last_write_time(file, ec);
  if (ec) return std::nullopt;
  return std::to_string(size) + "-" + std::to_string(mtime.time_since_epoch().count());
}

// Moves a relief into program coordinates as the dry run places it (pipeline_toolpath.cpp:
// relief.x_mm / y_mm in the stock, origin.xy centre, relief.top_offset_mm), so the relief, the
// carved stock and the toolpath share one frame.
void place_in_program(Heightfield& relief, const std::string& spec_json) {
  const auto spec = nlohmann::json::parse(spec_json, nullptr, false);
  if (!spec.is_object()) return;
  auto number = [&](const char* section, const char* key) {
    auto s = spec.find(section);
    if (s == spec.end() || !s->is_object()) return 0.0;
    auto v = s->find(key);
    return v != s->end() && v->is_number() ? v->get<double>() : 0.0;
  };
  const double x = number("relief", "x_mm"), y = number("relief", "y_mm");
  const double width =
      number("stock", "width_mm") > 0 ? number("stock", "width_mm") : x + relief.width_mm();
  const double height =
      number("stock", "height_mm") > 0 ? number("stock", "height_mm") : y + relief.height_mm();
  const auto origin = spec.find("origin");
  const bool centre =
      origin != spec.end() && origin->is_object() && origin->value("xy", "") == "center";
  relief.origin_x_mm = x - (centre ? width / 2 : 0.0);
  relief.origin_y_mm = y - (centre ? height / 2 : 0.0);
  const auto top = static_cast<float>(number("relief", "top_offset_mm"));
  for (float& z : relief.heights) z -= top;
}

}  // namespace

ApiResponse Api::job_3d(std::int64_t id, const std::string& what, const std::string& query,
                        const ApiRequest& req) {
  auto job = jobs_.store().get(id);
  if (!job) return error(Error{ErrorCode::not_found, "no job " + std::to_string(id)});
  const bool grid = what == "relief" || what == "carved";
  if (!grid && what != "toolpath")
    return error(Error{ErrorCode::not_found,
                       "no 3D data '" + what + "' (relief, carved, toolpath; see docs/api.md)"});
  auto max =
      grid ? max_parameter(query, 16, 1024, 256) : max_parameter(query, 1000, 1000000, 100000);
  if (!max) return error(max.error());
  const char* source = what == "relief"   ? "relief.png"
                       : what == "carved" ? "carved-stock.png"
                                          : "program.nc";
  const fs::path file = jobs_.job_dir(id) / source;
  const auto stamp = file_stamp(file);
  if (!stamp)
    return error(Error{
        ErrorCode::not_found,
        what + " data is not (yet) made for job " + std::to_string(id) +
            (job->input_kind == InputKind::gcode && grid ? " (a G-code job has no relief)" : "")});
  ApiResponse r;
  const std::string etag = "\"" + what + "-" + *stamp + "-" + std::to_string(*max) + "\"";
  r.headers.emplace_back("ETag", etag);
  r.headers.emplace_back("Cache-Control", "no-cache");
  if (req.if_none_match == etag) {
    r.status = 304;
    r.content_type.clear();
    return r;
  }
  r.content_type = "application/octet-stream";
  if (grid) {
    auto field = load_heightmap(file.string());
    if (!field) return error(field.error());
    if (what == "relief") place_in_program(*field, job->spec_json);
    r.body = encode_grid(downsample(*field, *max));
    return r;
  }
  cam::ReaderOptions reader;
  const MachineConfig* machine = job->machine.empty() ? nullptr : jobs_.machine(job->machine);
  reader.dialect = machine && machine->dialect == "linuxcnc" ? cam::GcodeDialect::linuxcnc
                                                             : cam::GcodeDialect::grbl;
  auto toolpath = cam::read_gcode_file(file, reader);
  if (!toolpath) return error(toolpath.error());
  r.body = encode_toolpath(
      decimate_polyline(toolpath_polyline(*toolpath, 0.05), 0.02, static_cast<std::size_t>(*max)));
  return r;
}

}  // namespace basso::server
