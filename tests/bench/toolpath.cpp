// Toolpath benchmarks (docs/performance.md, "Toolpaths and G-code"), side by side with LinuxCNC's
// image-to-gcode on the same job: a 1000 x 1000 px heightmap at 0.1 mm/px (depth 3 mm), 3 mm
// ball, stepover 5 px (0.5 mm), rows only (zig-zag), tolerance 0.01 mm.
//
// The relief picture comes from tests/bench/image_to_gcode_peer.py make-relief (written once to
// $TMPDIR/basso_bench_relief.png); BM_ImageToGcode runs the peer through the same script (its
// convert() only is timed, reported as manual time). Needs /usr/bin/python3 with python3-numpy,
// python3-pil and linuxcnc-uspace (scripts/deps.sh).
//
// Photographs (issue #13): the same job on real photographs used as depth maps, 5 mm deep, in
// both dialects (BM_PhotoJob), next to the peer on the same picture (BM_ImageToGcodePhoto): three
// kinds from Debian's opencv-doc (scripts/deps.sh): baboon (fur and whiskers), building (straight
// edges, windows), fruits (smooth shaded curves), each resized to 1000 x 1000 by the peer script.
// Counters: bytes, lines, the exact swept gouge (max_gouge_um), the mean |program - exact CL| at
// the samples of every pass (mean_dev_um), and from the program text read back: the planned time
// on config/machines/grbl-defaults.json and hobby-router.json, cutting and rapid length, retracts.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "basso/cam/arc_geometry.h"
#include "basso/cam/cl/cl_map.h"
#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/gcode/gcode_writer.h"
#include "basso/cam/job_spec.h"
#include "basso/cam/strategy/raster.h"
#include "basso/core/heightmap_io.h"
#include "bench/photo_figures.h"
#include "cam/toolpath_checks.h"

using namespace basso;
using namespace basso::cam;

namespace {

namespace fs = std::filesystem;

using bench::count_lines;
using bench::kPhotoDepthMm;
using bench::kPhotos;
using bench::max_gouge_mm;
using bench::photo;
using bench::photo_png;
using bench::process_cpu_s;
using bench::program_counters;
const std::string& kScript = bench::kPeerScript;

std::string relief_png() {
  static const std::string path = [] {
    const fs::path p = fs::temp_directory_path() / "basso_bench_relief.png";
    if (!fs::exists(p)) {
      const std::string cmd =
          "/usr/bin/python3 " + kScript + " make-relief " + p.string() + " 1000";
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

// BM_PhotoJob/corners:1: RasterOptions::corner_split_rad (GRBL's default $11 = 0.01 mm).
constexpr double kCornerSplitRad = 0.15;

JobSpec peer_job(GcodeDialect dialect) {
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

void BM_PeerJob(benchmark::State& state) {
  const GcodeDialect dialect = state.range(0) == 0 ? GcodeDialect::grbl : GcodeDialect::linuxcnc;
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
BENCHMARK(BM_PeerJob)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("linuxcnc")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The CL rows the raster needs (201 of 1000), without simplification or G-code.
void BM_PeerJobClRowsOnly(benchmark::State& state) {
  const Heightfield& field = relief();
  const Tool tool = peer_job(GcodeDialect::grbl).operations[0].tool;
  for (auto _ : state) {
    for (int r = 0; r < field.rows; r += 5) {
      auto row = cutter_location_row(field, tool, r);
      benchmark::DoNotOptimize(row->data());
    }
  }
}
BENCHMARK(BM_PeerJobClRowsOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

// LinuxCNC's image-to-gcode on the same picture and job, through
// tests/bench/image_to_gcode_peer.py.
void BM_ImageToGcode(benchmark::State& state) {
  const fs::path out = fs::temp_directory_path() / "basso_bench_peer.ngc";
  const fs::path json = fs::temp_directory_path() / "basso_bench_peer.json";
  const std::string cmd = "/usr/bin/python3 " + kScript + " run " + relief_png() + " " +
                          out.string() + " > " + json.string();
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) {
      state.SkipWithError(
          "image-to-gcode failed: is linuxcnc-uspace with python3-numpy installed?");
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

// --- Photographs (issue #13) ---

// Mean |program - exact CL| (mm) over the samples that the X passes of `tp` pass: every feed
// move along a lattice row, interpolated at each column it spans, against that row's exact CL.
double mean_deviation_mm(const Toolpath& tp, const Heightfield& field, const Tool& tool) {
  std::map<int, std::vector<float>> rows;
  double sum = 0;
  std::size_t n = 0;
  for (const auto& op : tp.operations)
    for (std::size_t i = 1; i < op.moves.size(); ++i) {
      const Point3 a = op.moves[i - 1].end, b = op.moves[i].end;
      const Move& m = op.moves[i];
      if ((m.kind != MoveKind::feed && !test::is_arc(m)) || std::abs(a.y - b.y) > 1e-9 ||
          std::abs(a.x - b.x) < 1e-9)
        continue;
      const double rf = (a.y - field.origin_y_mm) / field.pitch_mm;
      const int r = static_cast<int>(std::lround(rf));
      if (std::abs(rf - r) > 1e-6 || r < 0 || r >= field.rows) continue;
      auto it = rows.find(r);
      if (it == rows.end()) it = rows.emplace(r, *cutter_location_row(field, tool, r)).first;
      const int c0 = static_cast<int>(
          std::ceil((std::min(a.x, b.x) - field.origin_x_mm) / field.pitch_mm - 1e-6));
      const int c1 = static_cast<int>(
          std::floor((std::max(a.x, b.x) - field.origin_x_mm) / field.pitch_mm + 1e-6));
      // Arcs: fine chords, interpolated like the lines.
      std::vector<Point3> path{a};
      if (test::is_arc(m))
        for (const Point3& q : arc_chords(a, m, 1e-5)) path.push_back(q);
      else
        path.push_back(b);
      std::size_t seg = 0;
      const bool up = b.x > a.x;
      for (int c = std::max(0, up ? c0 : c1);
           up ? c <= std::min(field.cols - 1, c1) : c >= std::max(0, c0); c += up ? 1 : -1) {
        const double x = field.x_mm(c);
        while (seg + 2 < path.size() && (up ? path[seg + 1].x < x : path[seg + 1].x > x)) ++seg;
        const Point3 &p = path[seg], &q = path[seg + 1];
        const double t = std::abs(q.x - p.x) < 1e-12 ? 0.0 : (x - p.x) / (q.x - p.x);
        sum += std::abs(p.z + t * (q.z - p.z) - it->second[c]);
        ++n;
      }
    }
  return n ? sum / static_cast<double>(n) : 0.0;
}

// BM_PhotoJob's figures per photograph (linuxcnc dialect), for the ratios BM_ImageToGcodePhoto
// reports: counter name -> value.
std::map<int, std::map<std::string, double>>& basso_photo_figures() {
  static std::map<int, std::map<std::string, double>> figures;
  return figures;
}

void BM_PhotoJob(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const GcodeDialect dialect = state.range(1) == 0 ? GcodeDialect::grbl : GcodeDialect::linuxcnc;
  const bool corners = state.range(2) != 0;
  const Heightfield& field = photo(which);
  JobSpec job = peer_job(dialect);
  if (corners) job.operations[0].corner_split_rad = kCornerSplitRad;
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
  state.SetLabel(kPhotos[which]);
  state.counters["process_cpu_ms"] = cpu_s * 1000.0 / static_cast<double>(state.iterations());
  state.counters["bytes"] = static_cast<double>(gcode.size());
  state.counters["lines"] = static_cast<double>(count_lines(gcode));
  state.counters["max_gouge_um"] = max_gouge_mm(tp, field) * 1000.0;
  state.counters["mean_dev_um"] = mean_deviation_mm(tp, field, job.operations[0].tool) * 1000.0;
  std::size_t arcs = 0;
  for (const auto& op : tp.operations)
    for (const Move& m : op.moves) arcs += test::is_arc(m);
  state.counters["arcs"] = static_cast<double>(arcs);
  program_counters(state, gcode, "");
  if (dialect == GcodeDialect::linuxcnc) {
    auto& mine = basso_photo_figures()[2 * which + (corners ? 1 : 0)];
    for (const auto& [name, counter] : state.counters) mine[name] = counter.value;
  }
}
BENCHMARK(BM_PhotoJob)
    ->ArgsProduct({{0, 1, 2}, {0, 1}, {0, 1}})
    ->ArgNames({"photo", "linuxcnc", "corners"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// image-to-gcode on the same photograph (depth 5 mm): convert() time, bytes, and the same
// program counters as BM_PhotoJob from its G-code.
void BM_ImageToGcodePhoto(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const std::string name = kPhotos[which];
  const fs::path out = fs::temp_directory_path() / ("basso_bench_peer_" + name + ".ngc");
  const fs::path json = fs::temp_directory_path() / ("basso_bench_peer_" + name + ".json");
  const std::string cmd = "/usr/bin/python3 " + kScript + " run " + photo_png(which) + " " +
                          out.string() + " --depth-mm " + std::to_string(kPhotoDepthMm) + " > " +
                          json.string();
  std::string text;
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) {
      state.SkipWithError(
          "image-to-gcode failed: is linuxcnc-uspace with python3-numpy installed?");
      return;
    }
    std::ifstream in(json);
    std::stringstream s;
    s << in.rdbuf();
    text = s.str();
    auto field = [&](const std::string& key) {
      const auto p = text.find("\"" + key + "\": ");
      return p == std::string::npos ? 0.0 : std::atof(text.c_str() + p + key.size() + 4);
    };
    state.SetIterationTime(field("seconds"));
    state.counters["bytes"] = field("bytes");
    state.counters["lines"] = field("lines");
    state.counters["process_cpu_ms"] = field("cpu_seconds") * 1000.0;
  }
  state.SetLabel(name);
  std::ifstream in(out);
  std::stringstream program;
  program << in.rdbuf();
  program_counters(state, program.str(), "");
  // basso (BM_PhotoJob, linuxcnc dialect, same run) divided by the peer: bytes and planned times;
  // speed = the peer's convert() CPU over basso's plan + G-code CPU.
  // "corners_": the same with split corners (BM_PhotoJob/corners:1).
  for (const int corners : {0, 1}) {
    const auto it = basso_photo_figures().find(2 * which + corners);
    if (it == basso_photo_figures().end()) continue;
    auto& mine = it->second;
    const std::string tag = corners ? "corners_" : "";
    for (const char* key :
         {"bytes", "planned_s_grbl-defaults", "planned_s_hobby-router", "cutting_mm", "rapid_mm"})
      if (state.counters.count(key) && state.counters[key].value > 0)
        state.counters[tag + "basso_over_peer_" + key] = mine[key] / state.counters[key].value;
    state.counters[tag + "basso_retracts"] = mine["retracts"];
    if (mine["process_cpu_ms"] > 0)
      state.counters[tag + "speedup_cpu"] =
          state.counters["process_cpu_ms"].value / mine["process_cpu_ms"];
  }
}
BENCHMARK(BM_ImageToGcodePhoto)
    ->DenseRange(0, 2)
    ->ArgName("photo")
    ->Iterations(1)
    ->Repetitions(1)  // ~13 s of CPU per run: once per photograph
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
