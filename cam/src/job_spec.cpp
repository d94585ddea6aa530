#include "basso/cam/job_spec.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <numbers>

#include <nlohmann/json.hpp>

#include "basso/cam/job_spec_json.h"
#include "basso/cam/strategy/svg_path.h"
#include "json_fields.h"
#include "spec_problems.h"
#include "tool_json.h"

namespace basso::cam {

std::string_view to_string(Strategy s) {
  switch (s) {
    case Strategy::raster_x:
      return "raster-x";
    case Strategy::raster_y:
      return "raster-y";
    case Strategy::raster_xy:
      return "raster-xy";
    case Strategy::rough:
      return "rough";
    case Strategy::waterline:
      return "waterline";
    case Strategy::vcarve:
      return "vcarve";
  }
  return "raster-x";
}

Result<Strategy> strategy_from_string(std::string_view name) {
  for (auto s : {Strategy::raster_x, Strategy::raster_y, Strategy::raster_xy, Strategy::rough,
                 Strategy::waterline, Strategy::vcarve})
    if (name == to_string(s)) return s;
  return fail(ErrorCode::invalid_argument,
              "unknown strategy '" + std::string(name) +
                  "' (expected raster-x, raster-y, raster-xy, rough, waterline or vcarve)");
}

namespace {

using detail::add_problem;
using detail::field_path;
using detail::unknown_keys;
using nlohmann::json;

// Number field with a range check; `ok` says whether the value is acceptable.
void number(const json& j, const char* key, const std::string& path, double& out,
            std::vector<Error>& p, bool (*ok)(double), const char* rule) {
  if (!detail::read_number(j, key, path, out, p)) return;
  if (!std::isfinite(out) || !ok(out))
    add_problem(p, field_path(path, key), std::string("must be ") + rule);
}

bool positive(double v) { return v > 0; }
bool non_negative(double v) { return v >= 0; }
bool corner_turn(double v) { return v >= 0 && v < std::numbers::pi; }
bool ramp_angle(double v) { return v > 0 && v <= 45; }

template <class T>
void choice(const json& j, const char* key, const std::string& path, T& out, std::vector<Error>& p,
            const std::map<std::string, T, std::less<>>& names) {
  auto it = j.find(key);
  if (it == j.end()) return;
  const std::string field = field_path(path, key);
  std::string expected;
  for (const auto& [n, v] : names) expected += (expected.empty() ? "" : ", ") + n;
  if (!it->is_string()) return add_problem(p, field, "must be one of " + expected);
  auto found = names.find(it->get<std::string>());
  if (found == names.end())
    return add_problem(p, field, "'" + it->get<std::string>() + "' is not one of " + expected);
  out = found->second;
}

Tool resolve_tool(const json& op, const std::string& path, const ToolLibrary& lib,
                  std::vector<Error>& p, const char* key = "tool") {
  auto it = op.find(key);
  const std::string field = field_path(path, key);
  if (it == op.end()) {
    add_problem(p, field, "is required (a library tool name or a tool object)");
    return Tool{};
  }
  if (it->is_string()) {
    const std::string name = it->get<std::string>();
    if (const Tool* t = lib.find(name)) return *t;
    add_problem(p, field, "'" + name + "' is not in the tool library (" + lib.names() + ")");
    return Tool{};
  }
  Tool t = detail::tool_from_json(*it, field, Tool{}, p);
  if (t.name.empty()) t.name = "inline";
  return t;
}

// The vcarve keys (job_spec.h); they belong to that strategy only.
void parse_vcarve(const json& op, const std::string& path, const ToolLibrary& lib, OperationSpec& s,
                  std::vector<Error>& p) {
  const bool vcarve = s.strategy == Strategy::vcarve;
  for (const char* key : {"outline", "method", "max_depth_mm", "clearing_tool"})
    if (op.contains(key) && !vcarve)
      add_problem(p, field_path(path, key), "applies to the vcarve strategy only");
  if (!vcarve) return;
  if (op.contains("tool") && s.tool.kind != ToolKind::vbit)
    add_problem(p, path + ".tool", "vcarve needs a V-bit (kind vbit)");
  choice<VcarveMethod>(op, "method", path, s.vcarve_method, p,
                       {{"vector", VcarveMethod::vector}, {"raster", VcarveMethod::raster}});
  number(op, "max_depth_mm", path, s.max_depth_mm, p, non_negative,
         ">= 0 (0 = as deep as the V-bit allows)");
  if (op.contains("clearing_tool")) {
    s.clearing_tool = resolve_tool(op, path, lib, p, "clearing_tool");
    if (s.clearing_tool->kind != ToolKind::flat)
      add_problem(p, path + ".clearing_tool", "must be a flat end mill");
  }
  std::string d;
  if (!detail::read_string(op, "outline", path, d, p)) return;
  const auto problem = [&](const Error& e) {
    add_problem(p, path + ".outline",
                (e.column > 0 ? "column " + std::to_string(e.column) + ": " : "") + e.message);
  };
  auto sub = parse_svg_path(d);
  if (!sub) return problem(sub.error());
  auto outline = outline_of_subpaths(*sub);
  if (!outline) return problem(outline.error());
  if (auto ok = check_outline(*outline); !ok) return problem(ok.error());
  s.outline = std::move(*outline);
}

OperationSpec parse_operation(const json& op, const std::string& path, const ToolLibrary& lib,
                              std::vector<Error>& p) {
  OperationSpec s;
  if (!op.is_object()) {
    add_problem(p, path, "must be an object");
    return s;
  }
  unknown_keys(op, path,
               {"name",
                "strategy",
                "tool",
                "tool_number",
                "stepover_mm",
                "scallop_mm",
                "stepdown_mm",
                "stock_to_leave_mm",
                "cut",
                "entry",
                "ramp_angle_deg",
                "tolerance_mm",
                "clear",
                "pattern",
                "boundary",
                "corner_split_rad",
                "feed_mm_per_min",
                "plunge_mm_per_min",
                "spindle_rpm",
                "outline",
                "method",
                "max_depth_mm",
                "clearing_tool"},
               p);
  if (!op.contains("strategy")) add_problem(p, path + ".strategy", "is required");
  choice<Strategy>(op, "strategy", path, s.strategy, p,
                   {{"raster-x", Strategy::raster_x},
                    {"raster-y", Strategy::raster_y},
                    {"raster-xy", Strategy::raster_xy},
                    {"rough", Strategy::rough},
                    {"waterline", Strategy::waterline},
                    {"vcarve", Strategy::vcarve}});
  if (s.strategy == Strategy::waterline) s.cut = CutDirection::climb;
  if (s.strategy == Strategy::rough) s.stock_to_leave_mm = 0.3;
  s.tool = resolve_tool(op, path, lib, p);
  // Feed overrides for this operation.
  number(op, "feed_mm_per_min", path, s.tool.feed_mm_per_min, p, positive, "> 0");
  number(op, "plunge_mm_per_min", path, s.tool.plunge_mm_per_min, p, positive, "> 0");
  number(op, "spindle_rpm", path, s.tool.spindle_rpm, p, positive, "> 0");
  detail::read_string(op, "name", path, s.name, p);
  if (s.name.empty()) s.name = std::string(to_string(s.strategy)) + " " + s.tool.name;
  if (auto it = op.find("tool_number"); it != op.end()) {
    if (!it->is_number_integer() || it->get<long long>() < 1 || it->get<long long>() > 99)
      add_problem(p, path + ".tool_number", "must be an integer from 1 to 99");
    else
      s.tool_number = static_cast<int>(it->get<long long>());
  }
  number(op, "stepover_mm", path, s.stepover_mm, p, positive,
         "> 0 (omit it for the tool's default)");
  if (s.stepover_mm > s.tool.diameter_mm && s.tool.diameter_mm > 0)
    add_problem(p, path + ".stepover_mm",
                "must not exceed the tool diameter (" + detail::mm(s.tool.diameter_mm) + ")");
  number(op, "scallop_mm", path, s.scallop_mm, p, positive, "> 0");
  number(op, "stepdown_mm", path, s.stepdown_mm, p, positive, "> 0");
  number(op, "stock_to_leave_mm", path, s.stock_to_leave_mm, p, non_negative, ">= 0");
  number(op, "ramp_angle_deg", path, s.ramp_angle_deg, p, ramp_angle, "> 0 and <= 45 degrees");
  if (op.contains("tolerance_mm")) {
    double tol = 0.01;
    number(op, "tolerance_mm", path, tol, p, positive, "> 0");
    s.tolerance_mm = tol;
  }
  choice<CutDirection>(op, "cut", path, s.cut, p,
                       {{"zigzag", CutDirection::zigzag},
                        {"climb", CutDirection::climb},
                        {"conventional", CutDirection::conventional}});
  detail::read_bool(op, "clear", path, s.clear_levels, p);
  choice<bool>(op, "pattern", path, s.offset_loops, p, {{"raster", false}, {"offset", true}});
  choice<MachiningBoundary>(
      op, "boundary", path, s.boundary, p,
      {{"stock", MachiningBoundary::stock}, {"relief", MachiningBoundary::relief}});
  const bool raster = s.strategy == Strategy::raster_x || s.strategy == Strategy::raster_y ||
                      s.strategy == Strategy::raster_xy;
  if (op.contains("boundary") && !raster)
    add_problem(
        p, path + ".boundary",
        "applies to the raster strategies only (roughing and waterline clear the background)");
  number(op, "corner_split_rad", path, s.corner_split_rad, p, corner_turn, ">= 0 and < pi");
  if (op.contains("corner_split_rad") && !raster)
    add_problem(p, path + ".corner_split_rad", "applies to the raster strategies only");
  choice<RoughEntry>(op, "entry", path, s.entry, p,
                     {{"plunge", RoughEntry::plunge}, {"ramp", RoughEntry::ramp}});
  parse_vcarve(op, path, lib, s, p);
  return s;
}

void parse_top(const json& doc, JobSpec& job, std::vector<Error>& p) {
  unknown_keys(doc, "",
               {"stock", "relief", "origin", "border", "dialect", "safe_z_mm", "tolerance_mm",
                "spindle_dwell_s", "comments", "operations"},
               p);
  if (auto it = doc.find("stock"); it != doc.end()) {
    if (!it->is_object())
      add_problem(p, "stock", "must be an object");
    else {
      unknown_keys(*it, "stock", {"width_mm", "height_mm", "thickness_mm"}, p);
      number(*it, "width_mm", "stock", job.stock_width_mm, p, positive, "> 0");
      number(*it, "height_mm", "stock", job.stock_height_mm, p, positive, "> 0");
      number(*it, "thickness_mm", "stock", job.stock_thickness_mm, p, positive, "> 0");
    }
  }
  if (auto it = doc.find("relief"); it != doc.end()) {
    if (!it->is_object())
      add_problem(p, "relief", "must be an object");
    else {
      unknown_keys(*it, "relief", {"x_mm", "y_mm", "top_offset_mm"}, p);
      number(*it, "x_mm", "relief", job.relief_x_mm, p, non_negative, ">= 0");
      number(*it, "y_mm", "relief", job.relief_y_mm, p, non_negative, ">= 0");
      number(*it, "top_offset_mm", "relief", job.relief_top_offset_mm, p, non_negative, ">= 0");
    }
  }
  if (auto it = doc.find("origin"); it != doc.end()) {
    if (!it->is_object())
      add_problem(p, "origin", "must be an object");
    else {
      unknown_keys(*it, "origin", {"xy", "z"}, p);
      choice<XyOrigin>(*it, "xy", "origin", job.xy_origin, p,
                       {{"lower_left", XyOrigin::lower_left}, {"center", XyOrigin::center}});
      choice<ZOrigin>(*it, "z", "origin", job.z_origin, p,
                      {{"stock_top", ZOrigin::stock_top}, {"table", ZOrigin::table}});
    }
  }
  if (doc.contains("border")) {
    BorderMode b = BorderMode::open_air;
    choice<BorderMode>(doc, "border", "", b, p,
                       {{"open_air", BorderMode::open_air}, {"stock_top", BorderMode::stock_top}});
    job.border = b;
  }
  choice<GcodeDialect>(doc, "dialect", "", job.dialect, p,
                       {{"grbl", GcodeDialect::grbl}, {"linuxcnc", GcodeDialect::linuxcnc}});
  number(doc, "safe_z_mm", "", job.safe_z_mm, p, positive, "> 0");
  number(doc, "tolerance_mm", "", job.tolerance_mm, p, positive, "> 0");
  number(doc, "spindle_dwell_s", "", job.spindle_dwell_s, p, non_negative, ">= 0");
  detail::read_bool(doc, "comments", "", job.comments, p);
  if (job.z_origin == ZOrigin::table && !(job.stock_thickness_mm > 0))
    add_problem(p, "origin.z", "'table' needs stock.thickness_mm");
}

}  // namespace

Result<JobSpec> parse_job_spec(const json& doc, const ToolLibrary& library,
                               const std::string& source, std::vector<Error>* problems_out,
                               std::span<const std::string_view> set_aside) {
  std::vector<Error> p;
  JobSpec job;
  if (!doc.is_object()) {
    add_problem(p, "", "the job spec must be a JSON object");
  } else {
    parse_top(doc, job, p);
    std::erase_if(p, [&](const Error& e) {  // the wrapping document's own keys
      return std::find(set_aside.begin(), set_aside.end(), e.field) != set_aside.end() &&
             doc.contains(e.field);
    });
    auto it = doc.find("operations");
    if (it == doc.end() || !it->is_array() || it->empty()) {
      add_problem(p, "operations", "must be a non-empty array of operations");
    } else {
      for (std::size_t i = 0; i < it->size(); ++i)
        job.operations.push_back(
            parse_operation((*it)[i], "operations[" + std::to_string(i) + "]", library, p));
    }
    const double narrow = job.stock_width_mm > 0 && job.stock_height_mm > 0
                              ? std::min(job.stock_width_mm, job.stock_height_mm)
                              : (job.stock_width_mm > 0 ? job.stock_width_mm : job.stock_height_mm);
    for (std::size_t i = 0; i < job.operations.size(); ++i)
      // A V-carving bit cuts only with its tip's cone inside the outline: any width will do.
      if (narrow > 0 && job.operations[i].tool.diameter_mm > narrow &&
          job.operations[i].strategy != Strategy::vcarve)
        add_problem(p, "operations[" + std::to_string(i) + "].tool",
                    "is wider (" + detail::mm(job.operations[i].tool.diameter_mm) +
                        ") than the stock (" + detail::mm(narrow) + ")");
  }
  if (problems_out) *problems_out = p;
  if (!p.empty()) return std::unexpected(detail::combine(p, source, "job spec"));
  return job;
}

Result<JobSpec> parse_job_spec(std::string_view text, const ToolLibrary& library,
                               const std::string& source, std::vector<Error>* problems_out) {
  json doc = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return fail(ErrorCode::parse_error, "job spec is not valid JSON", source);
  return parse_job_spec(doc, library, source, problems_out, {});
}

GcodeOptions gcode_options(const JobSpec& job) {
  return {.dialect = job.dialect,
          .blend_tolerance_mm = job.tolerance_mm,
          .spindle_dwell_s = job.spindle_dwell_s,
          .comments = job.comments};
}

}  // namespace basso::cam
