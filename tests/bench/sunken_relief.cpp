// Sunken relief benchmarks (docs/performance.md, "Sunken reliefs and line drawings"), on a real
// photograph resized to 1024 x 768 (OpenCV's fruits.jpg from opencv-doc): XDoG and Canny line
// drawings with the §5.3.3 clean-up, the engraved-line relief, and the smooth sunken relief of the
// picture taken as a depth map (bright = near) with an elliptic figure mask and its Canny lines
// (default iterations). Goal: smooth sunken <= 2 s. And line drawings of real meshes (the Stanford
// bunny from opencv-doc, Wuson from assimp-testmodels) at 1024 px wide, with their sunken reliefs.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "basso/core/image_io.h"
#include "basso/core/line_drawing.h"
#include "basso/core/mesh_clean.h"
#include "basso/core/mesh_io.h"
#include "basso/core/mesh_lines.h"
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

const Mesh& real_mesh(const std::string& path) {
  static std::map<std::string, Mesh> cache;
  auto it = cache.find(path);
  if (it != cache.end()) return it->second;
  auto m = load_mesh(path);
  if (!m) {
    std::fprintf(stderr, "%s (install opencv-doc and assimp-testmodels)\n",
                 m.error().to_string().c_str());
    std::exit(1);
  }
  auto c = clean_mesh(*m, path);
  if (!c) std::exit(1);
  return cache[path] = std::move(c->mesh);
}

MeshLineOptions mesh_view() {
  MeshLineOptions o;
  o.width_mm = 102.3, o.pitch_mm = 0.1;  // 1024 samples across, plus the margin
  o.view = {0.3, 0.2, 1.0};
  return o;
}

void BM_MeshLines(benchmark::State& state, std::string path) {
  const Mesh& mesh = real_mesh(path);
  std::size_t pieces = 0;
  for (auto _ : state) {
    auto d = mesh_line_drawing(mesh, mesh_view());
    if (!d) return state.SkipWithError(d.error().to_string().c_str());
    pieces = d->segments.size();
    state.counters["contour"] = static_cast<double>(d->found[0]);
    state.counters["crease"] = static_cast<double>(d->found[2]);
    state.counters["suggestive"] = static_cast<double>(d->found[3]);
  }
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
  state.counters["visible_pieces"] = static_cast<double>(pieces);
}

void BM_MeshSmoothSunken(benchmark::State& state, std::string path) {
  auto d = mesh_line_drawing(real_mesh(path), mesh_view());
  if (!d) return state.SkipWithError(d.error().to_string().c_str());
  for (auto _ : state) {
    auto out = smooth_sunken_relief(d->depth, d->lines, {});
    if (!out) return state.SkipWithError(out.error().to_string().c_str());
  }
  state.SetLabel(std::to_string(d->depth.cols) + "x" + std::to_string(d->depth.rows));
}

}  // namespace

BENCHMARK_CAPTURE(BM_MeshLines, bunny, "/usr/share/doc/opencv-doc/examples/viz/data/bunny.ply")
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();
BENCHMARK_CAPTURE(BM_MeshLines, wuson, "/usr/share/assimp/models/STL/Wuson.stl")
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();
BENCHMARK_CAPTURE(BM_MeshSmoothSunken, bunny,
                  "/usr/share/doc/opencv-doc/examples/viz/data/bunny.ply")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly();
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
// CPU = the process's, all threads (the PCG's stencil passes and DCTs run on every core).
BENCHMARK(BM_SmoothSunken1024x768)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly();
BENCHMARK_MAIN();
