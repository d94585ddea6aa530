#include <chrono>
#include <fstream>
#include <future>
#include <sstream>

#include "basso/core/heightmap_io.h"
#include "basso/server/durable_file.h"
#include "pipeline_stages.h"

namespace basso::server {

using nlohmann::json;

namespace {

bool cancelled(const GenerationRequest& r) { return r.cancel.cancelled(); }

Result<std::string> read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return fail(ErrorCode::file_not_found, "cannot read the job input", p.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

Result<void> validate_job_spec(const std::string& spec_json, InputKind kind,
                               const std::filesystem::path& tools_file) {
  json spec = json::parse(spec_json, nullptr, false);
  if (spec.is_discarded() || !spec.is_object()) {
    Error e{ErrorCode::invalid_spec, "the job spec must be a JSON object"};
    e.field = "spec";
    return std::unexpected(e);
  }
  if (kind != InputKind::gcode) {
    auto relief = parse_relief_spec(spec);
    if (!relief) return std::unexpected(relief.error());
    if (kind == InputKind::mesh) {
      if (auto mesh = parse_mesh_relief_spec(spec); !mesh) return std::unexpected(mesh.error());
    }
    auto library = daemon_tool_library(tools_file);
    if (!library) return std::unexpected(library.error());
    auto job = cam::parse_job_spec(cam_spec_text(spec), *library, "spec");
    if (!job) return std::unexpected(job.error());
  }
  return {};
}

namespace {

// The relief files written on a thread of their own while the toolpath and the dry run run; the
// destructor waits, so no path out of generate() leaves it writing.
class BackgroundFiles {
 public:
  BackgroundFiles(const Heightfield& relief, const std::filesystem::path& dir, const CancelToken& cancel)
      : done_(std::async(std::launch::async, [&relief, dir, cancel] {
          const auto t0 = std::chrono::steady_clock::now();
          auto written = write_relief_files(relief, dir, cancel);
          return std::pair{std::move(written), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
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

}  // namespace

Result<GenerationResult> LibraryPipeline::generate(const GenerationRequest& request) {
  using clock = std::chrono::steady_clock;
  GenerationResult out;
  json report{{"job", request.job.id}, {"input_kind", std::string(to_string(request.job.input_kind))}};
  json spec = json::parse(request.job.spec_json, nullptr, false);
  if (spec.is_discarded()) spec = json::object();
  std::string program;
  if (request.job.input_kind == InputKind::gcode) {
    auto text = read_all(request.input);
    if (!text) return std::unexpected(text.error());
    program = std::move(*text);
  } else {
    auto relief_spec = parse_relief_spec(spec);
    if (!relief_spec) return std::unexpected(relief_spec.error());
    Result<Heightfield> relief;
    if (request.job.input_kind == InputKind::mesh) {
      auto mesh_spec = parse_mesh_relief_spec(spec);
      if (!mesh_spec) return std::unexpected(mesh_spec.error());
      relief = mesh_relief_stage(request, *mesh_spec, report, out.timings);
    } else {
      relief = relief_stage(request, *relief_spec, report, out.timings);
    }
    if (!relief) return std::unexpected(relief.error());
    if (cancelled(request)) return fail(ErrorCode::cancelled, "cancelled after the relief stage");
    BackgroundFiles files(*relief, request.out_dir, request.cancel);
    auto planned = toolpath_stage(request, *relief, spec, out.timings);
    if (!planned) return std::unexpected(planned.error());
    program = std::move(planned->gcode);
    if (cancelled(request)) return fail(ErrorCode::cancelled, "cancelled before the dry run");
    auto t2 = clock::now();
    if (auto d = dry_run_stage(request, *planned, *relief, report, out.warnings); !d) return std::unexpected(d.error());
    out.timings.push_back({"dry_run", std::chrono::duration<double>(clock::now() - t2).count()});
    if (auto written = files.wait(out.timings); !written) return std::unexpected(written.error());
  }
  if (cancelled(request)) return fail(ErrorCode::cancelled, "cancelled before the program was written");
  if (auto w = write_durably(request.out_dir / "program.nc", program); !w)
    return std::unexpected(w.error());
  auto t1 = clock::now();
  auto checked = program_stage(request, program, report, out.warnings);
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
