// CL map benchmarks (docs/performance.md, "CL maps"). The headline: a full CL map of a 2000x2000
// relief at 0.05 mm pitch for a 6 mm ball (R = 60 samples), goal <= 1 s on the 2-core VM.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <ctime>
#include <random>
#include <vector>

#include "basso/cam/cl/cl_map.h"

using namespace basso;
using namespace basso::cam;

namespace {

// A relief-like test piece: broad domes and waves, a raised plateau with vertical walls (lettering
// in a sign), a V-groove, and 5 µm of machining-scale noise. Depth about 4 mm.
Heightfield relief(int n, double pitch) {
  Heightfield f(n, n, pitch);
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> noise(-0.0025f, 0.0025f);
  const double size = n * pitch;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double x = c * pitch / size, y = r * pitch / size;
      double z = -3.0 + 1.2 * std::exp(-((x - 0.3) * (x - 0.3) + (y - 0.6) * (y - 0.6)) / 0.02);
      z += 0.4 * std::sin(40 * x) * std::cos(25 * y);
      if (x > 0.55 && x < 0.85 && y > 0.15 && y < 0.4 && std::fmod(x * 20, 1.0) < 0.6) z += 1.5;
      z -= 1.0 * std::max(0.0, 1.0 - std::abs(x + y - 1.1) * 40);
      f.at(r, c) = static_cast<float>(std::min(0.0, z)) + noise(rng);
    }
  return f;
}

// Worst case for pruning: white noise 2 mm deep.
Heightfield noise_field(int n, double pitch) {
  Heightfield f(n, n, pitch);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-2.0f, 0.0f);
  for (float& z : f.heights) z = u(rng);
  return f;
}

// Worst case for pruning: a 45° plane (slope 1) rising along X.
Heightfield plane45(int n, double pitch) {
  Heightfield f(n, n, pitch);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) f.at(r, c) = static_cast<float>((c - n) * pitch);
  return f;
}

Tool ball(double d) {
  Tool t;
  t.name = "ball";
  t.kind = ToolKind::ball;
  t.diameter_mm = d;
  return t;
}

Tool flat(double d) {
  Tool t;
  t.name = "flat";
  t.diameter_mm = d;
  return t;
}

Tool vbit60(double d) {
  Tool t;
  t.name = "v60";
  t.kind = ToolKind::vbit;
  t.diameter_mm = d;
  t.included_angle_deg = 60.0;
  return t;
}

// CPU time of the whole process (all worker threads), ms: on a VM shared with other builds the
// wall time is inflated by waiting for a core, this is the work itself.
double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

void run_map(benchmark::State& state, const Heightfield& f, const Tool& t,
             const ClMapOptions& o = {}) {
  const double cpu0 = process_cpu_ms();
  for (auto _ : state) {
    auto cl = cutter_location_map(f, t, o);
    if (!cl) state.SkipWithError(cl.error().to_string().c_str());
    benchmark::DoNotOptimize(cl);
  }
  state.counters["cpu_ms_all_threads"] =
      (process_cpu_ms() - cpu0) / static_cast<double>(state.iterations());
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(f.size()),
                                                   benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Map2000_Ball6_Pitch005(benchmark::State& state) {
  static const Heightfield f = relief(2000, 0.05);
  run_map(state, f, ball(6.0));
}
void BM_Map2000_Ball6_Pitch005_Noise(benchmark::State& state) {
  static const Heightfield f = noise_field(2000, 0.05);
  run_map(state, f, ball(6.0));
}
void BM_Map2000_Ball6_Pitch005_Plane45(benchmark::State& state) {
  static const Heightfield f = plane45(2000, 0.05);
  run_map(state, f, ball(6.0));
}
void BM_Map2000_Ball6_Pitch005_OneThread(benchmark::State& state) {
  static const Heightfield f = relief(2000, 0.05);
  run_map(state, f, ball(6.0), {.threads = 1});
}
void BM_Map2000_Ball6_Pitch005_Stock05(benchmark::State& state) {
  static const Heightfield f = relief(2000, 0.05);
  run_map(state, f, ball(6.0), {.stock_to_leave_mm = 0.5});
}
void BM_Map1000_Ball3_Pitch01(benchmark::State& state) {
  static const Heightfield f = relief(1000, 0.1);
  run_map(state, f, ball(3.0));
}
void BM_Map1000_Flat6_Pitch01(benchmark::State& state) {
  static const Heightfield f = relief(1000, 0.1);
  run_map(state, f, flat(6.0));
}
void BM_Map2000_Flat6_Pitch005(benchmark::State& state) {
  static const Heightfield f = relief(2000, 0.05);
  run_map(state, f, flat(6.0));
}
void BM_Map1000_Vbit60_6mm_Pitch01(benchmark::State& state) {
  static const Heightfield f = relief(1000, 0.1);
  run_map(state, f, vbit60(6.0));
}

// Rows every 5 samples (a 0.5 mm raster stepover) through cutter_location_row, one thread.
void BM_Rows1000_Ball3_Every5(benchmark::State& state) {
  static const Heightfield f = relief(1000, 0.1);
  const Tool t = ball(3.0);
  const double cpu0 = process_cpu_ms();
  for (auto _ : state)
    for (int r = 0; r < f.rows; r += 5) {
      auto row = cutter_location_row(f, t, r);
      benchmark::DoNotOptimize(row);
    }
  state.counters["cpu_ms_all_threads"] =
      (process_cpu_ms() - cpu0) / static_cast<double>(state.iterations());
}

// For contrast: the contract evaluated literally (precomputed disc offsets, scalar loop).
void brute_force(const Heightfield& f, const Tool& t, std::vector<float>& out) {
  const int P = static_cast<int>(std::floor((t.radius_mm() + 1e-9) / f.pitch_mm));
  struct Offset {
    int dr, dc;
    float h;
  };
  std::vector<Offset> disc;
  for (int dr = -P; dr <= P; ++dr)
    for (int dc = -P; dc <= P; ++dc) {
      const double d = f.pitch_mm * std::sqrt(double(dr * dr + dc * dc));
      if (d <= t.radius_mm() + 1e-9) disc.push_back({dr, dc, static_cast<float>(t.profile(d))});
    }
  out.assign(f.size(), 0.0f);
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.cols; ++c) {
      float best = -1e30f;
      for (const Offset& o : disc) {
        const int qr = r + o.dr, qc = c + o.dc;
        if (qr >= 0 && qr < f.rows && qc >= 0 && qc < f.cols)
          best = std::max(best, f.at(qr, qc) - o.h);
      }
      out[f.index(r, c)] = best;
    }
}

void BM_BruteForce200_Ball6_Pitch005(benchmark::State& state) {
  static const Heightfield f = relief(200, 0.05);
  std::vector<float> out;
  const double cpu0 = process_cpu_ms();
  for (auto _ : state) {
    brute_force(f, ball(6.0), out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["cpu_ms_all_threads"] =
      (process_cpu_ms() - cpu0) / static_cast<double>(state.iterations());
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(f.size()),
                                                   benchmark::Counter::kIsIterationInvariantRate);
}
void BM_Map200_Ball6_Pitch005(benchmark::State& state) {
  static const Heightfield f = relief(200, 0.05);
  run_map(state, f, ball(6.0), {.threads = 1});
}

}  // namespace

BENCHMARK(BM_Map2000_Ball6_Pitch005)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Map2000_Ball6_Pitch005_OneThread)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Map2000_Ball6_Pitch005_Noise)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Map2000_Ball6_Pitch005_Plane45)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Map2000_Ball6_Pitch005_Stock05)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Map2000_Flat6_Pitch005)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Map1000_Ball3_Pitch01)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Map1000_Flat6_Pitch01)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Map1000_Vbit60_6mm_Pitch01)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Rows1000_Ball3_Every5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BruteForce200_Ball6_Pitch005)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Map200_Ball6_Pitch005)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
