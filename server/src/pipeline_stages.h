#pragma once
// The stages LibraryPipeline runs, each a function of its inputs writing its artifacts. Private.

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "basso/cam/job_spec.h"
#include "basso/cam/tool_library.h"
#include "basso/core/bas_relief.h"
#include "basso/core/heightfield.h"
#include "basso/core/mesh_relief.h"
#include "basso/core/resample.h"
#include "basso/server/pipeline.h"

namespace basso::server {

// The "bas_relief" section of a job request (the daemon's addition to the cam job spec of
// docs/job-spec.md), 1:1 onto BasReliefOptions plus the relief's physical size.
struct ReliefSpec {
  BasReliefOptions options;
  GridRequest grid{.width_mm = 100.0};
  // bas_relief.tool_aware (default true): shape the relief for the ball tip of the job's
  // finishing operation's tool (cam/relief_tool.h), unless bas_relief.tool_radius_mm is given.
  bool tool_aware = true;
  std::string cam_spec;  // the spec's toolpath part, to find that tool
};
// Reads spec["bas_relief"] (absent = defaults); invalid_spec with the field "bas_relief.<name>".
Result<ReliefSpec> parse_relief_spec(const nlohmann::json& spec);

// The "mesh_relief" section of a mesh job's request (pipeline_mesh_relief.cpp), 1:1 onto
// MeshReliefOptions (view/up as "+z" or "AZ,EL"); invalid_spec with "mesh_relief.<name>".
Result<MeshReliefOptions> parse_mesh_relief_spec(const nlohmann::json& spec);

// Appends {stage, seconds since the previous lap} to a job's stage timings.
class StageClock {
 public:
  explicit StageClock(std::vector<StageTiming>& timings) : timings_(timings) {}
  void lap(const char* stage) {
    const auto now = std::chrono::steady_clock::now();
    timings_.push_back({stage, std::chrono::duration<double>(now - last_).count()});
    last_ = now;
  }

 private:
  std::vector<StageTiming>& timings_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// Picture or depth map → relief (polls request.cancel). Timings: decode (read, decode,
// resample), relief.
Result<Heightfield> relief_stage(const GenerationRequest& request, const ReliefSpec& spec,
                                 nlohmann::json& report, std::vector<StageTiming>& timings);
// 3D model → relief (mesh jobs; polls request.cancel). Timings: decode (read, parse, weld), relief.
// report["mesh"] gets the model's counts (triangles, welded vertices, boundary loops, ...).
Result<Heightfield> mesh_relief_stage(const GenerationRequest& request, const MeshReliefOptions& spec,
                                      nlohmann::json& report, std::vector<StageTiming>& timings);
// relief.png (+ relief.json scale sidecar), preview.png (relief.stl is on demand: make_relief_stl,
// pipeline.h; a stale one is removed); cancelled between files.
// LibraryPipeline runs it on its own thread while the toolpath and the dry run are computed.
Result<void> write_relief_files(const Heightfield& relief, const std::filesystem::path& dir,
                                const CancelToken& cancel);

// The cam part of a request: everything but the daemon's keys and "bas_relief".
std::string cam_spec_text(const nlohmann::json& spec);
// The tool library the daemon uses: tools_file, else cam's default path.
Result<cam::ToolLibrary> daemon_tool_library(const std::filesystem::path& tools_file);

struct PlannedProgram {
  std::string gcode;
  cam::Toolpath toolpath;
  cam::JobSpec job;
};
// Heightfield + cam spec → toolpath and G-code (cam's plan_job and writer); impossible_job
// lists every problem.
Result<PlannedProgram> toolpath_stage(const GenerationRequest& request, const Heightfield& relief,
                                      const nlohmann::json& spec, std::vector<StageTiming>& timings);

// Carves the planned toolpath into a stock Z-map and compares it with the relief: carved.png,
// error-map.png, report["dry_run"]. Warnings (rapids into material, deep plunges) are appended.
Result<void> dry_run_stage(const GenerationRequest& request, const PlannedProgram& planned,
                           const Heightfield& relief, nlohmann::json& report, std::vector<std::string>& warnings);

// program text → checks (line lengths, interpreter), planned run time, dry-run artifacts.
// Returns the streamable line count and planned seconds.
Result<std::pair<std::int64_t, double>> program_stage(const GenerationRequest& request,
                                                      const std::string& program, nlohmann::json& report,
                                                      std::vector<std::string>& warnings);

}  // namespace basso::server
