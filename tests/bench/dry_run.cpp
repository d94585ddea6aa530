// Dry-run benchmarks (docs/performance.md): the 1000 x 1000 raster job (100 x 100 mm at 0.1 mm,
// ~45k G-code lines, ball 3 mm) and a 2000 x 2000 stock with one million moves; plus the G-code
// reader and the run-time planner on the same program. Programs are generated here.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/simulate/dry_run.h"
#include "basso/cam/simulate/run_time_planner.h"

namespace {

using namespace basso::cam;

double relief(double x, double y) { return -1.5 - 1.4 * std::sin(x / 7.0) * std::cos(y / 9.0); }

// Zig-zag raster along X over size x size mm: rows `stepover` apart, segments `segment` long,
// Z following the relief (a finishing pass).
Toolpath raster(double size, double stepover, double segment) {
  Toolpath tp;
  tp.operations.emplace_back();
  auto& moves = tp.operations[0].moves;
  Move up{MoveKind::rapid, {0, 0, 5}};
  moves.push_back(up);
  int row = 0;
  for (double y = 0; y <= size + 1e-9; y += stepover, ++row) {
    const int n = static_cast<int>(std::lround(size / segment));
    for (int i = 0; i <= n; ++i) {
      const double x = row % 2 == 0 ? i * segment : size - i * segment;
      Move m{MoveKind::feed, {x, y, relief(x, y)}};
      m.feed_mm_per_min = 2000;
      moves.push_back(m);
    }
  }
  moves.push_back(Move{MoveKind::rapid, {moves.back().end.x, moves.back().end.y, 5}});
  return tp;
}

std::string as_gcode(const Toolpath& tp) {
  std::string text = "G21 G90 G17\nM3 S18000\n";
  char buf[96];
  for (const Move& m : tp.operations[0].moves) {
    if (m.kind == MoveKind::rapid)
      std::snprintf(buf, sizeof buf, "G0 X%.4f Y%.4f Z%.4f\n", m.end.x, m.end.y, m.end.z);
    else
      std::snprintf(buf, sizeof buf, "G1 X%.4f Y%.4f Z%.4f F%.0f\n", m.end.x, m.end.y, m.end.z,
                    m.feed_mm_per_min);
    text += buf;
  }
  return text + "M5\nM30\n";
}

Tool ball3() {
  Tool t;
  t.name = "ball3";
  t.kind = ToolKind::ball;
  t.diameter_mm = 3.0;
  return t;
}

DryRunOptions stock(double size) {
  DryRunOptions o;
  o.stock.size_x_mm = size;
  o.stock.size_y_mm = size;
  o.stock.thickness_mm = 20;
  o.stock.pitch_mm = 0.1;
  return o;
}

// 100 x 100 mm, stepover 0.3 mm (334 rows), 0.75 mm segments: ~45k moves.
// Arg: worker threads (1 = the single-thread cost, independent of how busy the machine is).
void BM_DryRun_Raster1000(benchmark::State& state) {
  const Toolpath tp = raster(100.0, 0.3, 0.75);
  auto options = stock(100.0);
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto r = dry_run(tp, ball3(), options);
    benchmark::DoNotOptimize(r);
  }
  state.counters["moves"] = static_cast<double>(tp.move_count());
}
BENCHMARK(BM_DryRun_Raster1000)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

// 200 x 200 mm (2001 x 2001 samples), stepover 0.2 mm, 0.2 mm segments: ~1M moves.
void BM_DryRun_2000_1M(benchmark::State& state) {
  const Toolpath tp = raster(200.0, 0.2, 0.2);
  auto options = stock(200.0);
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto r = dry_run(tp, ball3(), options);
    benchmark::DoNotOptimize(r);
  }
  state.counters["moves"] = static_cast<double>(tp.move_count());
}
BENCHMARK(BM_DryRun_2000_1M)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3);

void BM_ReadGcode_Raster1000(benchmark::State& state) {
  const std::string text = as_gcode(raster(100.0, 0.3, 0.75));
  for (auto _ : state) {
    auto tp = read_gcode(text);
    benchmark::DoNotOptimize(tp);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_ReadGcode_Raster1000)->Unit(benchmark::kMillisecond);

void BM_Planner_Raster1000(benchmark::State& state) {
  const Toolpath tp = raster(100.0, 0.3, 0.75);
  MachineProfile m;
  m.max_rate_mm_per_min = {5000, 5000, 1500};
  m.accel_mm_per_s2 = {400, 400, 150};
  for (auto _ : state) {
    auto e = estimate_run_time(tp, m);
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_Planner_Raster1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
