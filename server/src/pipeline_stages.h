#pragma once
// The daemon's side of generation: LibraryPipeline runs pipeline/'s stages and writes what they
// give into the job's directory (artifacts and report.json). Private.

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

// report["relief"]: the relief's grid and depth range and the picture's size.
nlohmann::json relief_report(const pipeline::ReliefStage& relief);
// relief.png (+ relief.json scale sidecar), relief.stl, preview.png; cancelled between files.
// LibraryPipeline runs it on its own thread while the toolpath and the dry run are computed.
Result<void> write_relief_files(const Heightfield& relief, const std::filesystem::path& dir,
                                const CancelToken& cancel);

// carved.png, error-map.png, report["dry_run"] and report["dry_run_tools"].
Result<void> write_dry_run_files(const pipeline::DryRunStage& dry_run, const std::filesystem::path& dir,
                                 nlohmann::json& report);

// program text → the streamer's line checks, the program read back and its planned run time
// (report["program"], report["run_time"]). Returns the streamable line count and planned seconds.
Result<std::pair<std::int64_t, double>> check_program(const GenerationRequest& request,
                                                      const std::string& program, nlohmann::json& report,
                                                      std::vector<std::string>& warnings);

}  // namespace basso::server
