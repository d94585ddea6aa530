#pragma once
// The stages of a job: picture, depth map or 3D model → relief → toolpath and G-code → dry run, and
// a G-code program → checks and run time. Each is a function of typed inputs that polls a cancel
// token where stopping is cheap (returning ErrorCode::cancelled, never a partial result) and
// reports its progress. They write no files: the front ends decide the artifacts (bassod's job
// directory, `basso toolpath -o`).

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "basso/base/cancel.h"
#include "basso/base/error.h"
#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/job_spec.h"
#include "basso/cam/simulate/dry_run.h"
#include "basso/cam/simulate/machine_profile.h"
#include "basso/cam/simulate/run_time_planner.h"
#include "basso/cam/toolpath.h"
#include "basso/core/heightfield.h"
#include "basso/core/mesh_clean.h"
#include "basso/core/mesh_io.h"
#include "basso/core/mesh_lines.h"
#include "basso/core/mesh_relief.h"
#include "basso/core/sunken_relief.h"
#include "basso/pipeline/job_document.h"

namespace basso::pipeline {

// How a stage runs. Default: nobody cancels, nobody listens.
struct StageControl {
  CancelToken cancel;
  // The stage's fraction done (0..1) and what it is working on ("relief", an operation's name).
  std::function<void(double fraction, std::string_view what)> progress;
};

struct ReliefInput {
  std::string picture;                // path of the picture or depth map
  InputKind kind = InputKind::image;  // heightmap: the picture is a depth map (ReliefMode::depth)
  ReliefSpec spec;
  double max_megapixels = 64.0;  // picture and grid size limit (ImageLoadOptions, GridRequest)
  // The job the relief is cut by: with spec.tool_aware and no bas_relief.tool_radius_mm, the ball
  // tip of its finishing operation's tool shapes the relief (cam/relief_tool.h). nullptr: none.
  const cam::JobSpec* job = nullptr;
};

struct ReliefStage {
  Heightfield relief;
  int picture_rows = 0, picture_cols = 0;
  double tool_radius_mm = 0.0;  // the ball the relief was shaped for, 0 = none
  std::string finishing_tool;   // the finishing operation's tool, "" when none was used
  double decode_s = 0.0;        // read, decode and resample, wall seconds
  double relief_s = 0.0;        // the relief itself
};

// Loads the picture and makes its relief with core's relief_from_picture.
Result<ReliefStage> relief_stage(const ReliefInput& input, const StageControl& control = {});

struct MeshReliefInput {
  std::string model;          // path of the STL, OBJ, PLY or OFF file
  MeshReliefOptions options;  // the document's mesh_relief section (options.clean: welding)
  std::optional<MeshSunkenSpec> sunken;  // the document's mesh_sunken: a sunken relief instead
  MeshLoadOptions load;                  // byte and triangle limits
  double max_megapixels = 64.0;          // grid size limit
};

// What the sunken kinds add to the stage's report.
struct MeshSunkenReport {
  MeshSunkenKind kind = MeshSunkenKind::lines;
  std::array<std::size_t, kMeshLineKinds> shown{};  // visible line pieces per MeshLineKind
  std::vector<SunkenEnergies> energies;  // smooth: per outer step, non-increasing; lines: none
};

struct MeshReliefStage {
  // The heightfield, its depth, sf and CG iterations. Sunken kinds: field in [−depth_mm, 0] with
  // the background exactly 0, model_depth_mm the figure's depth along the view, sf 0.
  MeshReliefResult relief;
  MeshReport mesh;        // the model's counts after cleaning (triangles, welds, boundaries, ...)
  double decode_s = 0.0;  // read, parse and weld, wall seconds
  double relief_s = 0.0;
  std::optional<MeshSunkenReport> sunken;  // set for the sunken kinds
};

// Loads and cleans the model (clean_mesh) and makes its relief by 3D unsharp masking
// (make_mesh_relief, Wang 2011 ch. 4) or, with input.sunken, its sunken relief (ch. 5: the line
// drawing, then engraved_line_relief or smooth_sunken_relief). Errors besides the loaders':
// bad_format "the view sees nothing" (no figure from this view) and "the line drawing is empty"
// (sunken-lines with no visible line).
Result<MeshReliefStage> mesh_relief_stage(const MeshReliefInput& input,
                                          const StageControl& control = {});

struct PlannedProgram {
  cam::Toolpath toolpath;
  std::string gcode;
  double toolpath_s = 0.0, gcode_s = 0.0;  // wall seconds
};

// The toolpath for `job` on `relief` (cam's plan_job) and its G-code (the job's dialect).
// Progress: the fraction of the whole job, with the name of the operation being planned.
Result<PlannedProgram> toolpath_stage(const Heightfield& relief, const cam::JobSpec& job,
                                      const StageControl& control = {});

struct DryRunStage {
  cam::DryRunOptions options;  // the stock as the job places it
  Heightfield target;          // the relief in work coordinates, as plan_job placed it
  cam::DryRunReport report;
  std::vector<std::string> warnings;  // rapids into material, deep plunges, gouges
};

// Carves `toolpath` (each operation with its own tool) into the stock the job places and
// compares it with the placed relief.
Result<DryRunStage> dry_run_stage(const Heightfield& relief, const cam::JobSpec& job,
                                  const cam::Toolpath& toolpath, const StageControl& control = {});

struct ProgramStage {
  cam::Toolpath toolpath;         // the program read back
  cam::RunTimeEstimate estimate;  // planned on the machine profile
  std::vector<std::string> warnings;
};

// A G-code program read back with the interpreter of its dialect and timed with `profile`.
Result<ProgramStage> program_stage(std::string_view program, cam::GcodeDialect dialect,
                                   const cam::MachineProfile& profile, const std::string& file);

// "1", "0.25", "0.013": a length for messages (at most 3 decimals, no trailing zeros).
std::string mm_text(double mm);

}  // namespace basso::pipeline
