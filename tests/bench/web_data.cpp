// The web page's 3D data (docs/performance.md): what bassod does per GET /api/jobs/{id}/3d/*
// request on a real input — examples/portrait.png (a 600 x 600 photograph) read as a depth map
// at 0.1 mm (60 x 60 mm), finished with a raster-x job (ball 3.175, 0.3 mm stepover).
//   relief grid: load the 16-bit relief.png + sidecar, block-mean it to 256 cells, encode;
//   toolpath: read program.nc with the G-code interpreter, flatten, decimate (0.02 mm), encode.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/gcode/gcode_writer.h"
#include "basso/cam/job_spec.h"
#include "basso/cam/tool_library.h"
#include "basso/core/heightmap_io.h"
#include "basso/server/grid_data.h"

namespace {

namespace fs = std::filesystem;
using namespace basso;

struct Inputs {
  fs::path dir = fs::temp_directory_path() / "basso-bench-web-data";
  std::string relief_png = (dir / "relief.png").string();
  std::string program;
};

const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs i;
    fs::create_directories(i.dir);
    DepthImageOptions depth;
    depth.depth_mm = 3.0;
    auto relief = load_depth_image(BASSO_SOURCE_DIR "/examples/portrait.png", depth);
    if (!relief || !save_heightmap(*relief, i.relief_png)) std::abort();
    auto library = cam::load_tool_library(BASSO_SOURCE_DIR "/config/tools.json");
    auto job = cam::parse_job_spec(
        R"({"operations": [{"strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 0.3}]})",
        *library, "bench");
    auto toolpath = cam::plan_job(*relief, *job);
    auto gcode = cam::write_gcode(*toolpath, cam::gcode_options(*job));
    if (!gcode) std::abort();
    i.program = *gcode;
    return i;
  }();
  return in;
}

void BM_ReliefGrid(benchmark::State& state) {
  const Inputs& in = inputs();
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto field = load_heightmap(in.relief_png);
    const std::string out =
        server::encode_grid(server::downsample(*field, static_cast<int>(state.range(0))));
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_ReliefGrid)->Arg(256)->Unit(benchmark::kMillisecond);

void BM_ToolpathData(benchmark::State& state) {
  const Inputs& in = inputs();
  cam::ReaderOptions reader;
  reader.dialect = cam::GcodeDialect::grbl;
  std::size_t before = 0, after = 0;
  for (auto _ : state) {
    auto toolpath = cam::read_gcode(in.program, reader);
    const auto path = server::toolpath_polyline(*toolpath, 0.05);
    const auto kept = server::decimate_polyline(path, 0.02, 100000);
    const std::string out = server::encode_toolpath(kept);
    before = path.size();
    after = kept.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["vertices_in"] = static_cast<double>(before);
  state.counters["vertices_out"] = static_cast<double>(after);
  state.counters["program_lines"] =
      static_cast<double>(std::count(in.program.begin(), in.program.end(), '\n'));
}
BENCHMARK(BM_ToolpathData)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
