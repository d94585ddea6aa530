// Toolpath benchmarks (docs/performance.md, "Toolpaths and G-code"), side by side with LinuxCNC's
// image-to-gcode on the same job: a 1000 x 1000 px heightmap at 0.1 mm/px (depth 3 mm), 3 mm
// ball, stepover 5 px (0.5 mm), rows only (zig-zag), tolerance 0.01 mm.
//
// The relief picture comes from tests/bench/image_to_gcode_peer.py make-relief (written once to
// $TMPDIR/basso_bench_relief.png); BM_ImageToGcode runs the peer through the same script (its
// convert() only is timed, reported as manual time). Needs /usr/bin/python3 with python3-numpy,
// python3-pil and linuxcnc-uspace (scripts/deps.sh).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "basso/cam/cl/cl_map.h"
#include "basso/cam/gcode/gcode_writer.h"
#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/job_spec.h"
#include "basso/cam/strategy/raster.h"
#include "basso/core/heightmap_io.h"

using namespace basso;
using namespace basso::cam;

namespace {

namespace fs = std::filesystem;

const std::string kScript = std::string(BASSO_SOURCE_DIR) + "/tests/bench/image_to_gcode_peer.py";

std::string relief_png() {
  static const std::string path = [] {
    const fs::path p = fs::temp_directory_path() / "basso_bench_relief.png";
    if (!fs::exists(p)) {
      const std::string cmd = "/usr/bin/python3 " + kScript + " make-relief " + p.string() + " 1000";
      if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "cannot make %s\n", p.c_str());
    }
    return p.string();
  }();
  return path;
}

const Heightfield& relief() {
  static const Heightfield field = [] {
    auto f = load_depth_image(relief_png(), {.depth_mm = 3.0, .pitch_mm = 0.1});
    if (!f) {
      std::fprintf(stderr, "%s\n", f.error().to_string().c_str());
      std::exit(1);
    }
    return *f;
  }();
  return field;
}

JobSpec peer_job(Dialect dialect) {
  JobSpec job;
  job.dialect = dialect;
  job.tolerance_mm = 0.01;
  OperationSpec op;
  op.strategy = Strategy::raster_x;
  op.tool.name = "ball3";
  op.tool.kind = ToolKind::ball;
  op.tool.diameter_mm = 3.0;
  op.tool.feed_mm_per_min = 1500;
  op.tool.plunge_mm_per_min = 400;
  op.tool.spindle_rpm = 18000;
  op.stepover_mm = 0.5;
  op.cut = CutDirection::zigzag;
  job.operations.push_back(op);
  return job;
}

// CPU time of the whole process (all threads), s.
double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + t.tv_nsec * 1e-9;
}

std::size_t count_lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// Lowest (z - CL) over the samples every feed move of the raster passes (rows: exact samples).
// Deepest gouge of the program into the sampled relief, by the exact swept-envelope criterion the
// strategies and the dry run use (cam/gouge_check.h): 0 means no move cuts below any sample.
double max_gouge_mm(const Toolpath& tp, const Heightfield& field) {
  double worst = 0.0;
  for (const auto& op : tp.operations) {
    const GougeChecker checker(field, op.tool);
    for (std::size_t i = 1; i < op.moves.size(); ++i)
      worst = std::max(worst, checker.gouge_mm(op.moves[i - 1].end, op.moves[i].end));
  }
  return worst;
}

void BM_PeerJob(benchmark::State& state) {
  const Dialect dialect = state.range(0) == 0 ? Dialect::grbl : Dialect::linuxcnc;
  const Heightfield& field = relief();
  const JobSpec job = peer_job(dialect);
  std::string gcode;
  Toolpath tp;
  double cpu_s = 0;
  for (auto _ : state) {
    const double c0 = process_cpu_s();
    auto planned = plan_job(field, job);
    if (!planned) {
      state.SkipWithError(planned.error().to_string().c_str());
      return;
    }
    auto text = write_gcode(*planned, gcode_options(job));
    benchmark::DoNotOptimize(text->data());
    gcode = std::move(*text);
    tp = std::move(*planned);
    cpu_s += process_cpu_s() - c0;
  }
  state.counters["process_cpu_ms"] = cpu_s * 1000.0 / static_cast<double>(state.iterations());
  state.counters["bytes"] = static_cast<double>(gcode.size());
  state.counters["lines"] = static_cast<double>(count_lines(gcode));
  // Zero gouge, checked outside the timing with the exact swept envelope of every move.
  state.counters["max_gouge_um"] = max_gouge_mm(tp, field) * 1000.0;
}
BENCHMARK(BM_PeerJob)->Arg(0)->Arg(1)->ArgName("linuxcnc")->Unit(benchmark::kMillisecond)->UseRealTime();

// The CL rows the raster needs (201 of 1000), without simplification or G-code.
void BM_PeerJobClRowsOnly(benchmark::State& state) {
  const Heightfield& field = relief();
  const Tool tool = peer_job(Dialect::grbl).operations[0].tool;
  for (auto _ : state) {
    for (int r = 0; r < field.rows; r += 5) {
      auto row = cutter_location_row(field, tool, r);
      benchmark::DoNotOptimize(row->data());
    }
  }
}
BENCHMARK(BM_PeerJobClRowsOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

// LinuxCNC's image-to-gcode on the same picture and job, through tests/bench/image_to_gcode_peer.py.
void BM_ImageToGcode(benchmark::State& state) {
  const fs::path out = fs::temp_directory_path() / "basso_bench_peer.ngc";
  const fs::path json = fs::temp_directory_path() / "basso_bench_peer.json";
  const std::string cmd = "/usr/bin/python3 " + kScript + " run " + relief_png() + " " + out.string() +
                          " > " + json.string();
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) {
      state.SkipWithError("image-to-gcode failed: is linuxcnc-uspace with python3-numpy installed?");
      return;
    }
    std::ifstream in(json);
    std::stringstream s;
    s << in.rdbuf();
    const std::string text = s.str();
    auto field = [&](const std::string& key) {
      const auto p = text.find("\"" + key + "\": ");
      return p == std::string::npos ? 0.0 : std::atof(text.c_str() + p + key.size() + 4);
    };
    state.SetIterationTime(field("seconds"));
    state.counters["bytes"] = field("bytes");
    state.counters["lines"] = field("lines");
    state.counters["process_cpu_ms"] = field("cpu_seconds") * 1000.0;
  }
}
BENCHMARK(BM_ImageToGcode)->Iterations(1)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
