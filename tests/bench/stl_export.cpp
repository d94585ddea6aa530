// Output stages of `basso relief` at relief sizes: binary STL of a closed solid (the issue asks
// for a 1000 x 1000 field in well under 2 s), heightmap PNG + sidecar, shaded preview, the
// picture decode of the bundled 600 x 600 16-bit example and of a gray photograph (against libpng
// alone), and the heightmap PNG's deflate on the
// reliefs of real photographs (Huffman-only in parallel parts against libdeflate's level 1). Files
// go to the system temp folder (page cache on these VMs; the numbers include the write() calls, not
// a disk sync).
#include <benchmark/benchmark.h>
#include <png.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "basso/core/bas_relief.h"
#include "basso/core/heightmap_io.h"
#include "basso/core/image_io.h"
#include "basso/core/png_file.h"
#include "basso/core/relief_from_picture.h"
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

// A real 8-bit gray photograph as PNG (opencv-doc's aloeGT.png, 1282 x 1110): basso's whole load
// (libpng, float samples, luminance) against libpng's decode of the same file alone.
const std::string kGrayPhotoPng = "/usr/share/doc/opencv-doc/examples/data/aloeGT.png";

void BM_LoadGrayPhotoPng(benchmark::State& state) {
  for (auto _ : state) {
    auto image = basso::load_gray_image(kGrayPhotoPng);
    if (!image) state.SkipWithError(image.error().to_string().c_str());
    benchmark::DoNotOptimize(image);
  }
}
BENCHMARK(BM_LoadGrayPhotoPng)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LibpngDecodeGrayPhoto(benchmark::State& state) {
  for (auto _ : state) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&image, kGrayPhotoPng.c_str())) {
      state.SkipWithError("libpng cannot read the photograph");
      return;
    }
    image.format = PNG_FORMAT_GRAY;
    std::vector<png_byte> pixels(PNG_IMAGE_SIZE(image));
    png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr);
    benchmark::DoNotOptimize(pixels);
  }
}
BENCHMARK(BM_LibpngDecodeGrayPhoto)->Unit(benchmark::kMillisecond)->UseRealTime();

// The 16-bit gray PNG image of the default relief of a photograph on a 1024-column grid.
basso::PngImage relief_png(const std::string& photo) {
  auto picture = basso::load_gray_image(photo);
  if (!picture) return {};
  basso::GridRequest grid;
  grid.width_mm = 102.3;
  grid.pitch_mm = 0.1;
  auto relief = basso::relief_from_picture(*picture, grid, {});
  if (!relief) return {};
  basso::PngImage m{relief->cols, relief->rows, 1, 16, {}};
  for (const float z : relief->heights)  // z in [−depth, 0]
    m.samples.push_back(static_cast<std::uint16_t>(std::lround((z / 5.0 + 1.0) * 65535.0)));
  return m;
}

void BM_ReliefPngDeflate(benchmark::State& state, const std::string& photo, bool huffman) {
  const basso::PngImage m = relief_png(photo);
  if (m.samples.empty()) {
    state.SkipWithError(("cannot read " + photo).c_str());
    return;
  }
  const basso::PngWriteOptions o{.compression_level = 1, .huffman_only = huffman};
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto png = basso::encode_png(m, o);
    if (!png) state.SkipWithError(png.error().to_string().c_str());
    bytes = png ? png->size() : 0;
    benchmark::DoNotOptimize(png);
  }
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
}
const std::string kOpencvData = "/usr/share/doc/opencv-doc/examples/data/";
const std::string kSkimageData = "/usr/lib/python3/dist-packages/skimage/data/";
BENCHMARK_CAPTURE(BM_ReliefPngDeflate, baboon_huffman, kOpencvData + "baboon.jpg", true);
BENCHMARK_CAPTURE(BM_ReliefPngDeflate, baboon_level1, kOpencvData + "baboon.jpg", false);
BENCHMARK_CAPTURE(BM_ReliefPngDeflate, building_huffman, kOpencvData + "building.jpg", true);
BENCHMARK_CAPTURE(BM_ReliefPngDeflate, building_level1, kOpencvData + "building.jpg", false);
BENCHMARK_CAPTURE(BM_ReliefPngDeflate, astronaut_huffman, kSkimageData + "astronaut.png", true);
BENCHMARK_CAPTURE(BM_ReliefPngDeflate, astronaut_level1, kSkimageData + "astronaut.png", false);
BENCHMARK_CAPTURE(BM_ReliefPngDeflate, coins_huffman, kSkimageData + "coins.png", true);
BENCHMARK_CAPTURE(BM_ReliefPngDeflate, coins_level1, kSkimageData + "coins.png", false);

}  // namespace

BENCHMARK_MAIN();
