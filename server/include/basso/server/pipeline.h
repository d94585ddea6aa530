#pragma once
// The generation seam: what a worker does with a queued job. The daemon's real implementation
// (LibraryPipeline, pipeline.cpp) runs the core and cam libraries — relief, toolpath, G-code,
// dry run — and writes the artifacts; tests may substitute a pipeline that blocks or fails on
// purpose to exercise the job manager (never one that pretends to generate).

#include <filesystem>
#include <string>
#include <vector>

#include "basso/base/cancel.h"
#include "basso/base/error.h"
#include "basso/server/config.h"
#include "basso/server/job.h"

namespace basso::server {

// Artifact file names under the job's directory, and their content types.
struct ArtifactInfo {
  const char* file;
  const char* content_type;
};
inline constexpr ArtifactInfo artifacts[] = {
    {"relief.png", "image/png"},         {"relief.stl", "model/stl"},
    {"preview.png", "image/png"},        {"program.nc", "text/x-gcode; charset=utf-8"},
    {"carved.png", "image/png"},         {"error-map.png", "image/png"},
    {"report.json", "application/json"},
};

struct GenerationRequest {
  const Job& job;
  std::filesystem::path input;    // the stored upload
  std::filesystem::path out_dir;  // the job's artifact directory (exists, may hold old files)
  const Limits& limits;
  const MachineConfig* machine = nullptr;  // nullptr for dry runs without machine
  std::filesystem::path tools_file;        // "" = none configured
  // Cancelled when the operator cancels (or the daemon stops): the pipeline and the libraries it
  // calls poll it and return ErrorCode::cancelled promptly. Default: nobody cancels.
  CancelToken cancel;
};

struct GenerationResult {
  std::int64_t lines_total = 0;    // streamable lines in program.nc
  double estimated_seconds = 0.0;  // planned run time (0 = unknown)
  std::vector<StageTiming> timings;
  std::vector<std::string> warnings;
};

class Pipeline {
 public:
  virtual ~Pipeline() = default;
  // Writes program.nc (always) and whatever other artifacts the input allows. Returns
  // cancelled when `cancel` was set.
  virtual Result<GenerationResult> generate(const GenerationRequest& request) = 0;
};

// The real pipeline: pipeline/'s stages over basso_core and basso_cam.
class LibraryPipeline final : public Pipeline {
 public:
  // Each job's parallel loops run on `threads_per_job` threads (0 = every hardware thread); the
  // daemon gives each generation worker its share of the cores.
  explicit LibraryPipeline(int threads_per_job = 0);
  Result<GenerationResult> generate(const GenerationRequest& request) override;

 private:
  int threads_per_job_;
};

// relief.stl is an on-demand artifact: generation writes relief.png and its sidecar only; the
// first GET of relief.stl makes it from them (written to a private temporary file, then renamed
// into place, so concurrent requests never see half a file) and later GETs serve that copy.
// `job_dir` is the job's artifact directory. Errors: file_not_found when the job has no relief
// (a G-code job, or generation not that far yet), the heightmap loader's and STL writer's errors.
Result<void> make_relief_stl(const std::filesystem::path& job_dir);

}  // namespace basso::server
