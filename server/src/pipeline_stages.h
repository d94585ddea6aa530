#pragma once
// The daemon's side of generation: LibraryPipeline runs pipeline/'s stages and writes what they
// give into the job's directory (artifacts and report.json), each file by write_durably. Private.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "basso/cam/tool_library.h"
#include "basso/pipeline/stages.h"
#include "basso/server/pipeline.h"

namespace basso::server {

// The tool library the daemon uses: tools_file, else cam's default path.
Result<cam::ToolLibrary> daemon_tool_library(const std::filesystem::path& tools_file);

// report["relief"]: the relief's grid and depth range, the picture's size and the finishing ball.
nlohmann::json relief_report(const pipeline::ReliefStage& relief);
// report["relief"] and report["mesh"] of a mesh job: the grid, depth and sf; the model's counts.
void mesh_relief_report(const pipeline::MeshReliefStage& relief, nlohmann::json& report);
// relief.png (+ relief.json scale sidecar), preview.png (relief.stl is on demand: make_relief_stl,
// pipeline.h; a stale one is removed); cancelled between files.
// LibraryPipeline runs it on its own thread while the toolpath and the dry run are computed.
Result<void> write_relief_files(const Heightfield& relief, const std::filesystem::path& dir,
                                const CancelToken& cancel);

// carved.png, carved-stock.png (+ .json, the web page's 3D view), error-map.png;
// report["dry_run"], report["dry_run_tools"] and report["toolpath"] (the program as planned).
Result<void> write_dry_run_files(const pipeline::DryRunStage& dry_run, const cam::Toolpath& planned,
                                 const std::filesystem::path& dir, nlohmann::json& report);

// program text → the streamer's line checks, the program read back and its planned run time
// (report["program"], report["run_time"]). Returns the streamable line count and planned seconds.
Result<std::pair<std::int64_t, double>> check_program(const GenerationRequest& request,
                                                      const std::string& program,
                                                      nlohmann::json& report,
                                                      std::vector<std::string>& warnings);

}  // namespace basso::server
