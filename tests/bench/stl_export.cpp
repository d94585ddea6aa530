// Output stages of `basso relief` at relief sizes: binary STL of a closed solid (the issue asks
// for a 1000 x 1000 field in well under 2 s), heightmap PNG + sidecar, shaded preview, and the
// picture decode of the bundled 600 x 600 16-bit example. Files go to the system temp folder
// (page cache on these VMs; the numbers include the write() calls, not a disk sync).
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "basso/core/heightmap_io.h"
#include "basso/core/image_io.h"
#include "basso/core/shaded_preview.h"
#include "basso/core/stl_export.h"

namespace {

basso::Heightfield wavy_field(int n) {
  basso::Heightfield f(n, n, 0.1);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      f.at(r, c) = static_cast<float>(-2.5 - 2.5 * std::sin(r * 0.05) * std::cos(c * 0.03));
  return f;
}

std::string temp_file(const char* name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

void BM_WriteStl(benchmark::State& state) {
  const basso::Heightfield f = wavy_field(static_cast<int>(state.range(0)));
  const std::string path = temp_file("basso-bench.stl");
  for (auto _ : state) {
    auto summary = basso::write_stl(f, path);
    if (!summary) state.SkipWithError(summary.error().to_string().c_str());
    benchmark::DoNotOptimize(summary);
  }
  state.counters["triangles"] = static_cast<double>(basso::stl_triangle_count(f.rows, f.cols));
  state.SetBytesProcessed(state.iterations() * 50 *
                          static_cast<std::int64_t>(basso::stl_triangle_count(f.rows, f.cols)));
  std::filesystem::remove(path);
}
BENCHMARK(BM_WriteStl)
    ->Arg(512)
    ->Arg(1000)
    ->Arg(2048)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_SaveHeightmap(benchmark::State& state) {
  const basso::Heightfield f = wavy_field(static_cast<int>(state.range(0)));
  const std::string path = temp_file("basso-bench-heightmap.png");
  for (auto _ : state) {
    auto ok = basso::save_heightmap(f, path);
    if (!ok) state.SkipWithError(ok.error().to_string().c_str());
  }
  std::filesystem::remove(path);
  std::filesystem::remove(basso::heightmap_sidecar_path(path));
}
BENCHMARK(BM_SaveHeightmap)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ShadedPreview(benchmark::State& state) {
  const basso::Heightfield f = wavy_field(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto image = basso::shade_heightfield(f);
    benchmark::DoNotOptimize(image);
  }
}
BENCHMARK(BM_ShadedPreview)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LoadExamplePicture(benchmark::State& state) {
  const std::string path = BASSO_SOURCE_DIR "/examples/portrait.png";
  for (auto _ : state) {
    auto image = basso::load_gray_image(path);
    if (!image) state.SkipWithError(image.error().to_string().c_str());
    benchmark::DoNotOptimize(image);
  }
}
BENCHMARK(BM_LoadExamplePicture)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
