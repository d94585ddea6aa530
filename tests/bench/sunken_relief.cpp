// Sunken relief benchmarks (docs/performance.md, "Sunken reliefs and line drawings"), on a real
// photograph resized to 1024 x 768 (OpenCV's fruits.jpg from opencv-doc): XDoG and Canny line
// drawings with the §5.3.3 clean-up, the engraved-line relief, and the smooth sunken relief of the
// picture taken as a depth map (bright = near) with an elliptic figure mask and its Canny lines
// (defaults: 3 outer steps x 3 ADMM steps x 5 PCG iterations). Goal: smooth sunken <= 2 s.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "basso/core/image_io.h"
#include "basso/core/line_drawing.h"
#include "basso/core/resample.h"
#include "basso/core/sunken_relief.h"

using namespace basso;

namespace {

const GrayImage& photo() {
  static const GrayImage image = [] {
    auto img = load_gray_image("/usr/share/doc/opencv-doc/examples/data/fruits.jpg");
    if (!img) {
      std::fprintf(stderr, "%s (install opencv-doc)\n", img.error().to_string().c_str());
      std::exit(1);
    }
    auto sized = resample(*img, 768, 1024);
    if (!sized) std::exit(1);
    return *sized;
  }();
  return image;
}

void BM_LineDrawingXdog(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(line_drawing(photo()));
}

void BM_LineDrawingCanny(benchmark::State& state) {
  LineDrawingOptions o;
  o.detector = LineDetector::canny;
  for (auto _ : state) benchmark::DoNotOptimize(line_drawing(photo(), o));
}

void BM_EngravedLineRelief(benchmark::State& state) {
  const GrayImage lines = *line_drawing(photo());
  for (auto _ : state) benchmark::DoNotOptimize(engraved_line_relief(lines, 1.0, 0.1));
}

void BM_SmoothSunken1024x768(benchmark::State& state) {
  const GrayImage& p = photo();
  Heightfield depth(p.rows, p.cols, 0.1, 0.0f);
  depth.mask.assign(depth.size(), 0);
  for (int r = 0; r < p.rows; ++r)
    for (int c = 0; c < p.cols; ++c) {
      const double x = (c - 512.0) / 480, y = (r - 384.0) / 360;
      if (x * x + y * y > 1) continue;
      depth.mask[depth.index(r, c)] = 1;
      depth.at(r, c) = 5.0f * p.at(r, c);
    }
  GrayImage masked = p;
  masked.mask = depth.mask;
  LineDrawingOptions lo;
  lo.detector = LineDetector::canny;
  const GrayImage lines = *line_drawing(masked, lo);
  double energy = 0;
  for (auto _ : state) {
    auto out = smooth_sunken_relief(depth, lines, {});
    if (!out) {
      state.SkipWithError(out.error().to_string().c_str());
      return;
    }
    energy = out->energies.back().total / out->initial.total;
  }
  state.counters["E_end/E_start"] = energy;
}

}  // namespace

BENCHMARK(BM_LineDrawingXdog)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();
BENCHMARK(BM_LineDrawingCanny)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();
BENCHMARK(BM_EngravedLineRelief)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();
BENCHMARK(BM_SmoothSunken1024x768)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly();
BENCHMARK_MAIN();
