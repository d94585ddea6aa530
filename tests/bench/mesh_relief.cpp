// Mesh → relief, end to end (parse a binary STL, weld, smooth, 3D unsharp mask, z-buffer, scale,
// write the 16-bit heightmap) on the synthetic bumpy spheres of the issue (143 360 and 999 696
// triangles, 1024 samples wide), each stage on its own, and real meshes from Debian packages
// (assimp-testmodels, opencv-doc, linuxcnc-uspace: open, non-manifold, multi-part). assimp's
// ReadFile (Triangulate | JoinIdenticalVertices) on the same files is the peer for parse + weld.
// CPU times are the process's, every thread's. Results: docs/performance.md. Run with
//   bench_mesh_relief --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <benchmark/benchmark.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <fstream>

#include "basso/base/heap.h"
#include "basso/core/heightmap_io.h"
#include "basso/core/mesh_io.h"
#include "basso/core/mesh_relief.h"
#include "basso/core/mesh_smooth.h"
#include "support/mesh_fixtures.h"

namespace {

namespace fs = std::filesystem;

// The bumpy sphere as a binary STL in the temp folder, written once per size.
std::string sphere_file(int triangles_k) {
  const fs::path p =
      fs::temp_directory_path() / ("basso-bench-bumpy-" + std::to_string(triangles_k) + "k.stl");
  if (!fs::exists(p)) {
    const basso::Mesh m = triangles_k >= 1000 ? basso::test::bumpy_sphere(1416, 354)
                                              : basso::test::bumpy_sphere(448, 161);
    std::ofstream(p, std::ios::binary) << basso::test::stl_binary(m);
  }
  return p.string();
}

// width 102.3 mm at 0.1 mm = 1024 columns.
basso::MeshReliefOptions kRelief{.width_mm = 102.3, .pitch_mm = 0.1};

void end_to_end(benchmark::State& state, const std::string& path,
                const basso::MeshReliefOptions& options) {
  const std::string out = (fs::temp_directory_path() / "basso-bench-mesh-relief.png").string();
  for (auto _ : state) {
    auto mesh = basso::load_mesh(path);
    if (!mesh) return state.SkipWithError(mesh.error().to_string().c_str());
    auto clean = basso::clean_mesh(*mesh, path);
    if (!clean) return state.SkipWithError(clean.error().to_string().c_str());
    auto relief = basso::make_mesh_relief(clean->mesh, options);
    if (!relief) return state.SkipWithError(relief.error().to_string().c_str());
    if (auto ok = basso::save_heightmap(relief->field, out); !ok)
      return state.SkipWithError(ok.error().to_string().c_str());
    state.counters["triangles"] = static_cast<double>(clean->report.triangles);
    state.counters["cg_iterations"] = relief->cg_iterations;
    state.counters["rows"] = relief->field.rows;
    state.counters["cols"] = relief->field.cols;
  }
}

void BM_bumpy_sphere_end_to_end(benchmark::State& state) {
  end_to_end(state, sphere_file(int(state.range(0))), kRelief);
}
BENCHMARK(BM_bumpy_sphere_end_to_end)
    ->Arg(143)
    ->Arg(1000)
    ->ArgName("ktriangles")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// The stages one by one on the bumpy spheres.
void BM_stage(benchmark::State& state) {
  const std::string path = sphere_file(int(state.range(0)));
  const int stage = int(state.range(1));
  auto mesh = basso::load_mesh(path);
  auto clean = basso::clean_mesh(*mesh, path);
  auto frame = basso::make_view_frame({0, 0, 1});
  const basso::ViewExtent e = basso::view_extent(clean->mesh.vertices, *frame);
  const basso::DepthGrid grid{1024, 1024, (e.u_max - e.u_min) / 1023, e.u_min, e.v_min};
  auto relief = basso::make_mesh_relief(clean->mesh, kRelief);
  const std::string out = (fs::temp_directory_path() / "basso-bench-mesh-stage.png").string();
  for (auto _ : state) {
    switch (stage) {
      case 0:
        benchmark::DoNotOptimize(basso::load_mesh(path));
        break;
      case 1:
        benchmark::DoNotOptimize(basso::clean_mesh(*mesh, path));
        break;
      case 2:
        benchmark::DoNotOptimize(basso::smooth_mesh(clean->mesh, {}));
        break;
      case 3:
        benchmark::DoNotOptimize(
            basso::render_depth(clean->mesh.vertices, clean->mesh.triangles, *frame, grid));
        break;
      case 4:
        benchmark::DoNotOptimize(basso::save_heightmap(relief->field, out));
        break;
    }
  }
  static const char* names[] = {"parse", "weld+topology", "smooth", "zbuffer_1024", "write_png"};
  state.SetLabel(names[stage]);
}
BENCHMARK(BM_stage)
    ->ArgsProduct({{143, 1000}, {0, 1, 2, 3, 4}})
    ->ArgNames({"ktriangles", "stage"})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

// Real meshes shipped by Debian packages (scripts/deps.sh installs them).
const char* kRealMeshes[] = {
    "/usr/share/assimp/models/STL/sphereWithHole.stl",  // open: a hole
    "/usr/share/assimp/models/STL/Spider_binary.stl",   // many parts, non-manifold
    "/usr/share/assimp/models/STL/Wuson.stl",           // ASCII STL
    "/usr/share/assimp/models/PLY/Wuson.ply",
    "/usr/share/assimp/models/OFF/Wuson.off",
    "/usr/share/assimp/models/OBJ/WusonOBJ.obj",
    "/usr/share/assimp/models/PLY/pond.0.ply",
    "/usr/share/doc/opencv-doc/examples/viz/data/bunny.ply",
    "/usr/share/doc/opencv-doc/examples/surface_matching/data/rs1_normals.ply",  // scan, open
    "/usr/share/doc/linuxcnc/examples/sample-configs/sim/axis/vismach/VMC_toolchange/carousel.stl",
};

void BM_real_end_to_end(benchmark::State& state, std::string path) {
  basso::MeshReliefOptions o{.width_mm = 102.3, .pitch_mm = 0.1};
  end_to_end(state, path, o);
}

void BM_assimp_read(benchmark::State& state, std::string path) {
  for (auto _ : state) {
    Assimp::Importer importer;
    const aiScene* scene =
        importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
    if (!scene) return state.SkipWithError(importer.GetErrorString());
    benchmark::DoNotOptimize(scene->mNumMeshes);
  }
}

void BM_basso_read(benchmark::State& state, std::string path) {
  for (auto _ : state) {
    auto mesh = basso::load_mesh(path);
    if (!mesh) return state.SkipWithError(mesh.error().to_string().c_str());
    auto clean = basso::clean_mesh(*mesh, path);
    benchmark::DoNotOptimize(clean);
  }
}

const int kRegistered = [] {
  for (const char* p : kRealMeshes) {
    if (!fs::exists(p)) continue;
    const std::string name = fs::path(p).filename().string();
    benchmark::RegisterBenchmark(("BM_real_end_to_end/" + name).c_str(), BM_real_end_to_end,
                                 std::string(p))
        ->Unit(benchmark::kMillisecond)
        ->MeasureProcessCPUTime()
        ->UseRealTime();
    benchmark::RegisterBenchmark(("BM_basso_read/" + name).c_str(), BM_basso_read, std::string(p))
        ->Unit(benchmark::kMillisecond)
        ->MeasureProcessCPUTime()
        ->UseRealTime();
    benchmark::RegisterBenchmark(("BM_assimp_read/" + name).c_str(), BM_assimp_read, std::string(p))
        ->Unit(benchmark::kMillisecond)
        ->MeasureProcessCPUTime()
        ->UseRealTime();
  }
  // The 1 M-triangle sphere through both readers too.
  benchmark::RegisterBenchmark("BM_basso_read/bumpy_1M.stl", BM_basso_read, sphere_file(1000))
      ->Unit(benchmark::kMillisecond)
      ->MeasureProcessCPUTime()
      ->UseRealTime();
  benchmark::RegisterBenchmark("BM_assimp_read/bumpy_1M.stl", BM_assimp_read, sphere_file(1000))
      ->Unit(benchmark::kMillisecond)
      ->MeasureProcessCPUTime()
      ->UseRealTime();
  return 0;
}();

}  // namespace

// As the basso command does (basso/base/heap.h), so the figures are the command's.
int main(int argc, char** argv) {
  basso::keep_freed_memory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
