// Waterline finishing and Z-level roughing on photographs (issue #13, docs/performance.md,
// "Session 9"): the job of tests/bench/toolpath.cpp's BM_PhotoJob (a 1000 x 1000 photograph from
// Debian's opencv-doc used as a depth map, 0.1 mm/px, 5 mm deep, tolerance 0.01 mm, linuxcnc
// dialect) with the strategy swapped:
//   BM_WaterlinePhoto: waterline, 3 mm ball, stepdown 0.5 mm, climb.
//   BM_RoughPhoto/ball:0: rough, 1/8" flat end mill (flat3.175: stepover 1.2 mm), stepdown 1 mm,
//     0.3 mm stock to leave, zig-zag rasters.
//   BM_RoughPhoto/ball:1: rough with the 3 mm ball, stepover 0.5 mm (image-to-gcode's roughing
//     mode rough-cuts with the finishing tool: tests/bench/waterline_roughing_photos.sh).
// Counters: process CPU, bytes, lines, the exact swept gouge of every move into the relief
// (max_gouge_um) and, for roughing, into the relief plus its stock to leave (max_leave_gouge_um:
// how far a roughing move cuts into the allowance), and from the program text read back: planned
// time on config/machines/grbl-defaults.json and hobby-router.json, cutting and rapid length,
// retracts. The whole process (start, decode, write) is timed by the script.
#include <benchmark/benchmark.h>

#include <string>
#include <utility>

#include "basso/cam/gcode/gcode_writer.h"
#include "basso/cam/job_spec.h"
#include "bench/photo_figures.h"

using namespace basso;
using namespace basso::cam;

namespace {

using bench::count_lines;
using bench::kPhotos;
using bench::max_gouge_mm;
using bench::photo;
using bench::process_cpu_s;
using bench::program_counters;

Tool library_tool(const std::string& name, ToolKind kind, double diameter, double feed,
                  double plunge, double stepover) {
  Tool t;
  t.name = name;
  t.kind = kind;
  t.diameter_mm = diameter;
  t.feed_mm_per_min = feed;
  t.plunge_mm_per_min = plunge;
  t.spindle_rpm = 20000;
  t.stepover_mm = stepover;
  return t;
}

// config/tools.json's ball3 and flat3.175.
Tool ball3() { return library_tool("ball3", ToolKind::ball, 3.0, 1500, 400, 0.5); }
Tool flat3() { return library_tool("flat3.175", ToolKind::flat, 3.175, 1200, 350, 1.2); }

JobSpec photo_job(const OperationSpec& op) {
  JobSpec job;
  job.dialect = GcodeDialect::linuxcnc;
  job.tolerance_mm = 0.01;
  job.operations.push_back(op);
  return job;
}

void run_job(benchmark::State& state, const Heightfield& field, const JobSpec& job,
             double stock_to_leave_mm) {
  std::string gcode;
  Toolpath tp;
  double cpu_s = 0;
  for (auto _ : state) {
    const double c0 = process_cpu_s();
    auto planned = plan_job(field, job);
    if (!planned) return state.SkipWithError(planned.error().to_string().c_str());
    auto text = write_gcode(*planned, gcode_options(job));
    benchmark::DoNotOptimize(text->data());
    gcode = std::move(*text);
    tp = std::move(*planned);
    cpu_s += process_cpu_s() - c0;
  }
  state.counters["process_cpu_ms"] = cpu_s * 1000.0 / static_cast<double>(state.iterations());
  state.counters["bytes"] = static_cast<double>(gcode.size());
  state.counters["lines"] = static_cast<double>(count_lines(gcode));
  // Outside the timing: every move by the exact swept test.
  state.counters["max_gouge_um"] = max_gouge_mm(tp, field, 0.0) * 1000.0;
  if (stock_to_leave_mm > 0)
    state.counters["max_leave_gouge_um"] = max_gouge_mm(tp, field, stock_to_leave_mm) * 1000.0;
  program_counters(state, gcode);
}

void BM_WaterlinePhoto(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  OperationSpec op;
  op.strategy = Strategy::waterline;
  op.tool = ball3();
  op.stepdown_mm = 0.5;
  op.cut = CutDirection::climb;
  state.SetLabel(kPhotos[which]);
  run_job(state, photo(which), photo_job(op), 0.0);
}
BENCHMARK(BM_WaterlinePhoto)
    ->DenseRange(0, 2)
    ->ArgName("photo")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_RoughPhoto(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const bool ball = state.range(1) != 0;
  OperationSpec op;
  op.strategy = Strategy::rough;
  op.tool = ball ? ball3() : flat3();
  op.stepdown_mm = 1.0;
  op.stock_to_leave_mm = 0.3;
  op.cut = CutDirection::zigzag;
  state.SetLabel(kPhotos[which]);
  run_job(state, photo(which), photo_job(op), op.stock_to_leave_mm);
}
BENCHMARK(BM_RoughPhoto)
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->ArgNames({"photo", "ball"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
