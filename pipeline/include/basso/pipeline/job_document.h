#pragma once
// The job document: one typed value for what a job asks for, read once from its JSON text with
// every problem reported at once, each with its field path. The document is the cam job spec of
// docs/job-spec.md plus the daemon's keys (docs/api.md): "machine", "name", "dry_run",
// "input_kind", the "bas_relief" section and (mesh jobs) the "mesh_relief" section. `basso toolpath
// --spec` and bassod read it alike.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "basso/base/error.h"
#include "basso/cam/job_spec.h"
#include "basso/cam/tool_library.h"
#include "basso/core/bas_relief.h"
#include "basso/core/mesh_lines.h"
#include "basso/core/mesh_relief.h"
#include "basso/core/resample.h"

namespace basso::pipeline {

// What a job is made from.
enum class InputKind { image, heightmap, gcode, mesh };
std::string_view to_string(InputKind kind);  // "image", "heightmap", "gcode", "mesh"
std::optional<InputKind> input_kind_from(std::string_view text);

// The "bas_relief" section, 1:1 onto BasReliefOptions plus the relief's physical size.
struct ReliefSpec {
  BasReliefOptions options;
  GridRequest grid{.width_mm = 100.0};  // width_mm or height_mm and pitch_mm; default 100 mm wide
  // bas_relief.tool_aware (default true): shape the relief for the ball tip of the job's finishing
  // operation's tool (cam/relief_tool.h), unless bas_relief.tool_radius_mm is given.
  bool tool_aware = true;
};

// The sunken kinds of the "mesh_relief" section (Wang 2011 ch. 5; core's mesh_lines.h and
// sunken_relief.h), as `basso relief MODEL --kind sunken-lines|sunken`: the model's line drawing
// engraved depth_mm deep (sunken-lines, §5.4), or the smooth sunken relief of its z-buffer with the
// drawing cut in (sunken, §5.5). Background exactly 0 (the stock top), everything <= 0.
enum class MeshSunkenKind {
  lines,   // "sunken-lines"
  smooth,  // "sunken"
};
std::string_view to_string(MeshSunkenKind kind);  // "sunken-lines", "sunken"

struct MeshSunkenSpec {
  MeshSunkenKind kind = MeshSunkenKind::lines;
  double depth_mm = 2.0;  // mesh_relief.depth_mm: the deepest cut, mm, (0, 1000]; default 2
  // view, up, width_mm, height_mm, pitch_mm and the line keys of the section (crease_deg,
  // suggestive_threshold, smoothing_passes, stroke_width_px, contours, creases, suggestive).
  MeshLineOptions lines;
};

// The top-level keys that belong to the daemon, not to the cam job spec, in document order.
inline constexpr std::string_view daemon_keys[] = {"machine",    "name",       "dry_run",
                                                   "input_kind", "bas_relief", "mesh_relief"};

struct JobDocument {
  std::optional<std::string> machine;   // "machine": the bassod machine to stream to
  std::optional<std::string> name;      // "name": the job's display name
  std::optional<bool> dry_run;          // "dry_run": generate and stop at ready
  std::optional<InputKind> input_kind;  // "input_kind": what the input file is
  ReliefSpec relief;                    // "bas_relief" (absent = defaults)
  MeshReliefOptions mesh_relief;  // "mesh_relief" (absent = defaults; view/up "+z" or "AZ,EL")
  // "mesh_relief" with kind "sunken-lines" or "sunken": the sunken relief to make instead of a bas
  // or high one (mesh_relief then only gives the welding tolerance, mesh_relief.clean).
  std::optional<MeshSunkenSpec> mesh_sunken;
  std::optional<cam::JobSpec> toolpath;  // everything else, tools resolved; absent for G-code input
  std::vector<std::string> present_daemon_keys;  // which daemon_keys the text had, in that order
};

struct DocumentOptions {
  // The input the job is for. gcode: the document has no relief or toolpath part, only the
  // daemon's keys are read. nullopt: the document's own "input_kind", else image.
  std::optional<InputKind> kind;
  // Resolves library tool names; required unless the input is G-code.
  const cam::ToolLibrary* tools = nullptr;
  std::string source;  // named in errors: the file, or "spec" in the daemon
};

// Reads `text`. Errors: parse_error with line and column (not JSON); invalid_spec: one problem as
// that Error with its field (e.g. "bas_relief.gamma: must be a number"), several as one Error
// listing every one on a line of its own ("<field> <message>"), as cam's job spec does.
Result<JobDocument> parse_job_document(std::string_view text, const DocumentOptions& options);

}  // namespace basso::pipeline
