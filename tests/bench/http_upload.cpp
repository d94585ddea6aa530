// bassod speed: time from POST /api/jobs of a 1-megapixel picture to the program being ready
// (relief → toolpath → G-code → dry run → checks), over real HTTP on loopback, in-process daemon,
// with the per-stage timings the job reports (GET /api/jobs/{id} stage_timings) as counters.
// Goal (issue 6): <= 1 s. Also GET /api/jobs/{id} round trips on one keep-alive connection.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "basso/cam/simulate/dry_run_output.h"
#include "basso/cli/http_client.h"
#include "basso/server/daemon.h"

#include <nlohmann/json.hpp>

namespace {

using namespace basso;
using namespace basso::server;
using namespace basso::cli;

// A 1000 x 1000 gray picture with soft shapes (a medallion-like test pattern).
std::string picture_png(const std::filesystem::path& dir, int n) {
  cam::RgbImage img;
  img.rows = img.cols = n;
  img.pixels.resize(static_cast<std::size_t>(n) * n * 3);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double x = (c - n / 2.0) / n, y = (r - n / 2.0) / n;
      const double v =
          0.5 + 0.25 * std::sin(12 * std::hypot(x, y)) + 0.2 * std::cos(9 * x) * std::sin(7 * y);
      const auto g = static_cast<std::uint8_t>(std::clamp(v, 0.0, 1.0) * 255);
      auto* p = img.at(r, c);
      p[0] = p[1] = p[2] = g;
    }
  const auto path = dir / "picture.png";
  (void)cam::write_png(img, path.string());
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Bench {
  std::filesystem::path dir;
  std::unique_ptr<Daemon> daemon;
  Bench() {
    dir = std::filesystem::temp_directory_path() /
          ("basso-bench-" + std::to_string(std::random_device{}()));
    std::filesystem::create_directories(dir / "machines");
    std::ofstream(dir / "bassod.json")
        << R"({"listen": "127.0.0.1:0", "data_dir": "data", "machines_dir": "machines",
      "tools_file": ")" BASSO_SOURCE_DIR R"(/config/tools.json", "workers": 2})";
    auto c = load_config(dir / "bassod.json");
    if (!c) throw std::runtime_error(c.error().to_string());
    auto d = Daemon::open(*c);
    if (!d) throw std::runtime_error(d.error().to_string());
    daemon = std::move(*d);
    if (auto s = daemon->start(); !s) throw std::runtime_error(s.error().to_string());
  }
  ~Bench() {
    daemon->stop();
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};

std::string state_of(const std::string& body) {
  auto p = body.find("\"state\":\"");
  return p == std::string::npos ? "" : body.substr(p + 9, body.find('"', p + 9) - p - 9);
}

// examples/emblem-job.json scaled to a 1000 x 1000 picture: the relief 100 mm wide at 0.1 mm
// (1 M samples), the same 5 mm margin on a 110 x 110 x 12 mm stock, the same raster-x finishing
// with the 3.175 mm ball at 0.8 mm stepover, and the daemon's dry run (dry_run: stop at ready).
constexpr const char* kEmblem1MpSpec = R"({"name": "emblem-1mp", "dry_run": true,
  "bas_relief": {"width_mm": 100, "pitch_mm": 0.1, "depth_mm": 3},
  "stock": {"width_mm": 110, "height_mm": 110, "thickness_mm": 12},
  "relief": {"x_mm": 5, "y_mm": 5},
  "operations": [{"name": "finish", "strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 0.8}]})";

// One shared daemon for every repetition: the first job pays the one-time costs (FFTW plans,
// tool library), later ones are the steady state the median reports.
Bench& shared_bench() {
  static Bench bench;
  return bench;
}

// Submits, polls GET /api/jobs/{id} every 2 ms until ready; the job's stage_timings (seconds)
// become counters in ms.
void BM_UploadToProgramReady_1MP(benchmark::State& state) {
  Bench& bench = shared_bench();
  HttpClient client(ServerUrl{"127.0.0.1", bench.daemon->port()});
  static const std::string png = picture_png(bench.dir, 1000);
  auto [body, type] = multipart_form(
      {{"spec", kEmblem1MpSpec, "", "application/json"}, {"file", png, "p.png", "image/png"}});
  std::map<std::string, double> stage_ms;
  for (auto _ : state) {
    auto r = client.request("POST", "/api/jobs", body, type);
    if (!r || r->status != 201) {
      state.SkipWithError("submit failed");
      return;
    }
    const auto id = nlohmann::json::parse(r->body).at("id").get<std::int64_t>();
    std::string s, last;
    do {
      auto g = client.request("GET", "/api/jobs/" + std::to_string(id));
      s = g && g->status == 200 ? state_of(g->body) : "failed";
      if (g) last = g->body;
      if (s != "ready" && s != "failed") std::this_thread::sleep_for(std::chrono::milliseconds(2));
    } while (s != "ready" && s != "failed");
    if (s != "ready") {
      state.SkipWithError(("generation failed: " + last).c_str());
      return;
    }
    state.PauseTiming();
    const auto job = nlohmann::json::parse(last);
    for (auto it = job["stage_timings"].begin(); it != job["stage_timings"].end(); ++it)
      stage_ms[it.key()] += it->get<double>() * 1e3;
    state.ResumeTiming();
  }
  for (const auto& [stage, ms] : stage_ms)
    state.counters[stage + "_ms"] =
        benchmark::Counter(ms / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_UploadToProgramReady_1MP)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(7);

void BM_GetJob_KeepAlive(benchmark::State& state) {
  Bench bench;
  HttpClient client(ServerUrl{"127.0.0.1", bench.daemon->port()});
  auto [body, type] =
      multipart_form({{"spec", R"({"dry_run": true})", "", "application/json"},
                      {"file", "G21 G90\nG0 X1 Y1\nG1 X2 F100\n", "a.nc", "text/x-gcode"}});
  auto r = client.request("POST", "/api/jobs", body, type);
  if (!r || r->status != 201) {
    state.SkipWithError("submit failed");
    return;
  }
  for (auto _ : state) {
    auto g = client.request("GET", "/api/jobs/1");
    if (!g || g->status != 200) state.SkipWithError("GET failed");
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GetJob_KeepAlive)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
