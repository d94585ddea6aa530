// V-carve benchmarks (docs/performance.md, "V-carving"): the 5,000-segment outline (a
// closed wavy ring, 60° V-bit 25 mm wide so no floor) by the vector method (medial axis → linked
// toolpath) and the raster method (target grid at 0.1 mm → V-bit raster), and a real outline: the
// traced edge of a thresholded photograph (OpenCV's HappyFish.jpg from opencv-doc, 0.1 mm/px).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "basso/cam/strategy/vcarve.h"
#include "basso/core/image_io.h"

using namespace basso;
using namespace basso::cam;

namespace {

Tool vbit60() {
  Tool t;
  t.name = "v60";
  t.kind = ToolKind::vbit;
  t.diameter_mm = 25;
  t.included_angle_deg = 60;
  t.flute_length_mm = 40;
  return t;
}

// A closed outline with `n` segments: a wavy annulus, outer and inner loops of n/2 segments.
Outline wavy_ring(int n) {
  Outline o;
  for (int loop = 0; loop < 2; ++loop) {
    std::vector<Point2> p;
    const int m = n / 2;
    for (int k = 0; k < m; ++k) {
      const double a = 2 * std::numbers::pi * k / m * (loop == 0 ? 1 : -1);
      const double r = (loop == 0 ? 40.0 : 25.0) + 2.0 * std::sin(17 * a);
      p.push_back({r * std::cos(a), r * std::sin(a)});
    }
    o.loops.push_back(std::move(p));
  }
  return o;
}

const Outline& traced_photo() {
  static const Outline outline = [] {
    auto img = load_gray_image("/usr/share/doc/opencv-doc/examples/data/HappyFish.jpg");
    if (!img) {
      std::fprintf(stderr, "%s (install opencv-doc)\n", img.error().to_string().c_str());
      std::exit(1);
    }
    Heightfield f(img->rows, img->cols, 0.1, 0.0f);
    f.mask.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) f.mask[i] = img->values[i] < 0.5f;
    auto o = outline_of_mask(f);
    if (!o) std::exit(1);
    return *o;
  }();
  return outline;
}

std::size_t segments(const Outline& o) {
  std::size_t n = 0;
  for (const auto& l : o.loops) n += l.size();
  return n;
}

void run(benchmark::State& state, const Outline& o, VcarveMethod method) {
  VcarveOptions opt;
  opt.method = method;
  std::size_t moves = 0;
  for (auto _ : state) {
    auto ops = vcarve(o, vbit60(), opt);
    if (!ops) {
      state.SkipWithError(ops.error().to_string().c_str());
      return;
    }
    moves = ops->back().moves.size();
    benchmark::DoNotOptimize(ops);
  }
  state.counters["segments"] = static_cast<double>(segments(o));
  state.counters["moves"] = static_cast<double>(moves);
}

void BM_VcarveVector5000(benchmark::State& state) {
  run(state, wavy_ring(5000), VcarveMethod::vector);
}
void BM_VcarveRaster5000(benchmark::State& state) {
  run(state, wavy_ring(5000), VcarveMethod::raster);
}
void BM_VcarveVectorPhoto(benchmark::State& state) {
  run(state, traced_photo(), VcarveMethod::vector);
}

}  // namespace

BENCHMARK(BM_VcarveVector5000)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();
BENCHMARK(BM_VcarveRaster5000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly();
BENCHMARK(BM_VcarveVectorPhoto)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();
BENCHMARK_MAIN();
