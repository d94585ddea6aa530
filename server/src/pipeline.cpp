// LibraryPipeline: one job document, pipeline/'s stages in order, the artifacts in the job's
// directory (each by write_durably: complete on disk or absent).
#include <chrono>
#include <fstream>
#include <future>
#include <sstream>

#include "basso/base/file_io.h"
#include "basso/base/parallel.h"
#include "pipeline_stages.h"

namespace basso::server {

using nlohmann::json;

namespace {

bool cancelled(const GenerationRequest& r) { return r.cancel.cancelled(); }

// The relief files written on a thread of their own while the toolpath and the dry run run; the
// destructor waits, so no path out of generate() leaves it writing.
class BackgroundFiles {
 public:
  BackgroundFiles(const Heightfield& relief, const std::filesystem::path& dir,
                  const CancelToken& cancel)
      : done_(std::async(std::launch::async, [&relief, dir, cancel] {
          const auto t0 = std::chrono::steady_clock::now();
          auto written = write_relief_files(relief, dir, cancel);
          return std::pair{
              std::move(written),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
        })) {}
  // Waits; the files' result, its time appended to `timings` as "relief_files".
  Result<void> wait(std::vector<StageTiming>& timings) {
    auto [written, seconds] = done_.get();
    timings.push_back({"relief_files", seconds});
    return written;
  }

 private:
  std::future<std::pair<Result<void>, double>> done_;
};

// The relief of a picture, depth map or 3D model, its timings and report entries.
Result<Heightfield> make_relief(const GenerationRequest& request, const pipeline::JobDocument& doc,
                                const pipeline::StageControl& control, json& report,
                                GenerationResult& out) {
  if (request.job.input_kind == InputKind::mesh) {
    auto relief =
        pipeline::mesh_relief_stage({.model = request.input.string(),
                                     .options = doc.mesh_relief,
                                     .sunken = doc.mesh_sunken,
                                     .load = {.max_bytes = request.limits.max_mesh_bytes,
                                              .max_triangles = request.limits.max_mesh_triangles},
                                     .max_megapixels = request.limits.max_megapixels},
                                    control);
    if (!relief) return std::unexpected(relief.error());
    out.timings.push_back({"decode", relief->decode_s});
    out.timings.push_back({"relief", relief->relief_s});
    mesh_relief_report(*relief, report);
    return std::move(relief->relief.field);
  }
  auto relief = pipeline::relief_stage({.picture = request.input.string(),
                                        .kind = request.job.input_kind,
                                        .spec = doc.relief,
                                        .max_megapixels = request.limits.max_megapixels,
                                        .job = &*doc.toolpath},
                                       control);
  if (!relief) return std::unexpected(relief.error());
  out.timings.push_back({"decode", relief->decode_s});
  out.timings.push_back({"relief", relief->relief_s});
  report["relief"] = relief_report(*relief);
  return std::move(relief->relief);
}

// Picture or model → relief → toolpath → G-code → dry run, with the relief files written beside
// them.
Result<std::string> generate_program(const GenerationRequest& request, json& report,
                                     GenerationResult& out) {
  auto library = daemon_tool_library(request.tools_file);
  if (!library) return std::unexpected(library.error());
  auto doc = pipeline::parse_job_document(
      request.job.spec_json,
      {.kind = request.job.input_kind, .tools = &*library, .source = "spec"});
  if (!doc) return std::unexpected(doc.error());
  const pipeline::JobDocument& document = *doc;
  if (!document.toolpath)  // parse_job_document gives every picture or model job one
    return fail(ErrorCode::internal, "the job document has no toolpath part");
  const cam::JobSpec& job = *document.toolpath;
  const pipeline::StageControl control{.cancel = request.cancel};
  auto relief = make_relief(request, document, control, report, out);
  if (!relief) return std::unexpected(relief.error());
  if (cancelled(request)) return fail(ErrorCode::cancelled, "cancelled after the relief stage");
  BackgroundFiles files(*relief, request.out_dir, request.cancel);
  auto planned = pipeline::toolpath_stage(*relief, job, control);
  if (!planned) return std::unexpected(planned.error());
  out.timings.push_back({"toolpath", planned->toolpath_s});
  out.timings.push_back({"gcode", planned->gcode_s});
  if (cancelled(request)) return fail(ErrorCode::cancelled, "cancelled before the dry run");
  const auto t0 = std::chrono::steady_clock::now();
  auto dry = pipeline::dry_run_stage(*relief, job, planned->toolpath, control);
  if (!dry) return std::unexpected(dry.error());
  if (auto w = write_dry_run_files(*dry, planned->toolpath, request.out_dir, report); !w)
    return std::unexpected(w.error());
  out.warnings.insert(out.warnings.end(), dry->warnings.begin(), dry->warnings.end());
  out.timings.push_back(
      {"dry_run", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
  if (auto written = files.wait(out.timings); !written) return std::unexpected(written.error());
  return std::move(planned->gcode);
}

}  // namespace

LibraryPipeline::LibraryPipeline(int threads_per_job) : threads_per_job_(threads_per_job) {}

Result<GenerationResult> LibraryPipeline::generate(const GenerationRequest& request) {
  using clock = std::chrono::steady_clock;
  // This job's share of the cores: every parallel loop of the libraries below runs on it.
  const ThreadExecutor share(threads_per_job_);
  const ExecutorScope scope(share);
  GenerationResult out;
  json report{{"job", request.job.id},
              {"input_kind", std::string(to_string(request.job.input_kind))}};
  auto program = request.job.input_kind == InputKind::gcode
                     ? read_whole_file(request.input, "job input")
                     : generate_program(request, report, out);
  if (!program) return std::unexpected(program.error());
  if (cancelled(request))
    return fail(ErrorCode::cancelled, "cancelled before the program was written");
  if (auto w = write_durably(request.out_dir / "program.nc", *program); !w)
    return std::unexpected(w.error());
  auto t1 = clock::now();
  auto checked = check_program(request, *program, report, out.warnings);
  if (!checked) return std::unexpected(checked.error());
  out.timings.push_back({"check", std::chrono::duration<double>(clock::now() - t1).count()});
  out.lines_total = checked->first;
  out.estimated_seconds = checked->second;
  json timings = json::object();
  for (const auto& t : out.timings) timings[t.stage] = t.seconds;
  report["stage_seconds"] = timings;
  report["warnings"] = out.warnings;
  if (auto w = write_durably(request.out_dir / "report.json", report.dump(2) + "\n"); !w)
    return std::unexpected(w.error());
  return out;
}

}  // namespace basso::server
