#pragma once
// The job spec: one JSON document that says what to carve and how — stock, where the relief sits in
// it, the chain of operations (tool, strategy, stepover/stepdown, feeds) and the G-code dialect.
// The CLI (`basso toolpath --spec`) and the daemon accept the same document; docs/job-spec.md
// describes every field with a full example.
//
// Validation lists EVERY problem at once: parse_job_spec returns one invalid_spec Error whose
// message has a line per problem ("operations[1].stepover_mm must be > 0"), and fills `problems`
// with them one by one (for an API that returns them as a list).

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "basso/base/cancel.h"
#include "basso/cam/cl/cl_map.h"
#include "basso/cam/gcode/gcode_writer.h"
#include "basso/cam/strategy/milling.h"
#include "basso/cam/strategy/roughing.h"
#include "basso/cam/strategy/vcarve.h"
#include "basso/cam/tool_library.h"
#include "basso/cam/toolpath.h"
#include "basso/core/heightfield.h"

namespace basso::cam {

enum class Strategy { raster_x, raster_y, raster_xy, rough, waterline, vcarve };
// "raster-x", "raster-y", "raster-xy", "rough", "waterline", "vcarve"
std::string_view to_string(Strategy s);
Result<Strategy> strategy_from_string(std::string_view name);

enum class XyOrigin { lower_left, center };  // G-code X/Y zero: the stock's lower-left or centre
enum class ZOrigin { stock_top, table };  // G-code Z zero: the stock top or the table (spoilboard)

struct OperationSpec {
  std::string name;  // default: "<strategy> <tool name>"
  Strategy strategy = Strategy::raster_x;
  Tool tool;                       // from the library or inline, with the feed overrides applied
  int tool_number = 0;             // T word; 0 = numbered 1, 2, ... by first use of each tool
  double stepover_mm = 0.0;        // 0 = from scallop_mm, else the tool's default (> 0 when given)
  double scallop_mm = 0.0;         // raster: target scallop height, mm (>= 0, 0 = unused)
  double stepdown_mm = 1.0;        // rough, waterline: level spacing, mm (> 0)
  double stock_to_leave_mm = 0.0;  // allowance, mm (>= 0); rough defaults to 0.3
  CutDirection cut = CutDirection::zigzag;  // waterline defaults to climb
  RoughEntry entry = RoughEntry::plunge;    // rough
  bool offset_loops = false;    // rough: "pattern": "offset" (offset loops) or "raster" (default)
  double ramp_angle_deg = 3.0;  // rough ramps, degrees (0 < a <= 45)
  MachiningBoundary boundary = MachiningBoundary::stock;  // raster: "boundary": "stock" | "relief"
  double corner_split_rad = 0.0;  // raster: RasterOptions::corner_split_rad (0 = off, [0, pi))
  bool clear_levels = false;      // waterline: contour-parallel clearing at each level (spacing:
                                  // stepover_mm or the tool's default)
  std::optional<double> tolerance_mm;  // overrides the job's tolerance
  // vcarve (vcarve.h): the closed outline from "outline" (SVG path data in mm, y up after the
  // flip, placed with its bounding box's lower-left at the relief's corner); none = the relief's
  // mask edge. "method": "vector" (default) or "raster"; "max_depth_mm" (0 = the V-bit's cone);
  // "clearing_tool" (a flat end mill, library name or object) for the floor.
  std::optional<Outline> outline;
  VcarveMethod vcarve_method = VcarveMethod::vector;
  double max_depth_mm = 0.0;
  std::optional<Tool> clearing_tool;
};

struct JobSpec {
  // Stock block, mm. 0 width/height = the relief's footprint plus its placement; 0 thickness =
  // unknown (then the depth check is skipped and origin z "table" is refused).
  double stock_width_mm = 0.0, stock_height_mm = 0.0, stock_thickness_mm = 0.0;
  double relief_x_mm = 0.0, relief_y_mm = 0.0;  // relief's lower-left corner in the stock, mm
  double relief_top_offset_mm = 0.0;  // material top: how far below the stock top the relief's
                                      // zero level lies, mm (>= 0)
  XyOrigin xy_origin = XyOrigin::lower_left;
  ZOrigin z_origin = ZOrigin::stock_top;
  std::optional<BorderMode> border;  // default: stock_top when the stock is larger than the
                                     // relief, open_air when the relief covers it
  GcodeDialect dialect = GcodeDialect::grbl;
  double safe_z_mm = 5.0;                 // retract height above the stock top, mm (> 0)
  double tolerance_mm = 0.01;             // path simplification chord tolerance, mm (> 0)
  double spindle_dwell_s = 2.0;           // G4 after spindle start, s (>= 0)
  bool comments = false;                  // G-code comments
  std::vector<OperationSpec> operations;  // at least one, run in order
  // Not part of the JSON: plan_job polls it between operations and hands it to the strategies;
  // once cancelled plan_job returns ErrorCode::cancelled. Default: a token nobody cancels.
  CancelToken cancel;
};

// Parses and validates a job spec. Library tool names are resolved against `library`.
Result<JobSpec> parse_job_spec(std::string_view json, const ToolLibrary& library,
                               const std::string& source = {},
                               std::vector<Error>* problems = nullptr);

// Problems that need the relief: tool wider than the stock, relief deeper than the stock or than a
// tool's flutes, relief not fitting the stock. Code impossible_job, fields as in the spec.
std::vector<Error> impossible_job_problems(const JobSpec& job, const Heightfield& relief);

// Progress of plan_job: the fraction (0..1) of the whole job and the operation being computed.
using PlanProgress = std::function<void(double fraction, std::size_t operation)>;

// The Toolpath for the job on `relief` (whose origin is ignored: the spec places it), in work
// coordinates (origin options applied). Errors: impossible_job (all problems listed), the
// strategies' errors, cancelled when job.cancel was cancelled.
Result<Toolpath> plan_job(const Heightfield& relief, const JobSpec& job,
                          const PlanProgress& progress = {});

// Writer options for the job's dialect, tolerance, dwell and comments.
GcodeOptions gcode_options(const JobSpec& job);

}  // namespace basso::cam
