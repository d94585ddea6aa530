// Streaming speed over a real pty against the simulated GRBL controller with 115200-baud
// emulation (11,520 bytes/s each way) and an instant machine, so the link is the only limit.
// Character counting (grbl's stream.py method) vs classic send-and-wait, for short (~20 byte)
// and long (~60 byte) lines. Counters: link_use_pct = program bytes / (time × 11,520 B/s),
// lines_per_s. Time is manual: first job byte sent → last job line acknowledged.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "basso/protocol/serial_port_stream.h"
#include "basso/protocol/stream_session.h"
#include "basso/sim/grbl_simulator.h"

namespace {

using namespace basso;
using namespace std::chrono_literals;

constexpr unsigned kBaud = 115200;
constexpr double kBytesPerSecond = kBaud / 10.0;

// `n` feed moves of exactly `bytes` bytes on the wire (text + '\n').
protocol::StreamProgram program_of(int n, std::size_t bytes) {
  std::string text = "G1F3000\n";
  for (int i = 0; i < n; ++i) {
    char line[96];
    int len = std::snprintf(line, sizeof line, "G1X%d.%03dY%d", i % 300, i % 1000, i % 97);
    std::string l(line, static_cast<std::size_t>(len));
    if (l.size() + 1 < bytes) l += "Z-0." + std::string(bytes - l.size() - 5, '1');
    text += l.substr(0, bytes - 1) + "\n";
  }
  return *protocol::prepare_program(text, "bench.nc");
}

void stream_once(benchmark::State& state, protocol::grbl::StreamMethod method,
                 std::size_t line_bytes, int lines, int poll_ms, double latency_ms) {
  double total_bytes = 0, total_lines = 0, total_s = 0;
  for (auto _ : state) {
    sim::GrblSimulatorOptions so;
    so.link = sim::SimLink::pty;
    so.baud = kBaud;
    so.controller.speed = 0;  // instant machine
    so.reply_latency_ms = latency_ms;
    sim::GrblSimulator simulator(so);
    if (!simulator.start()) {
      state.SkipWithError("simulator did not start");
      return;
    }
    auto link = protocol::open_serial_port(simulator.endpoint(), {.baud = kBaud});
    if (!link) {
      state.SkipWithError(link.error().message.c_str());
      return;
    }
    protocol::grbl::StreamerOptions o;
    o.method = method;
    o.status_poll_interval = std::chrono::milliseconds(poll_ms);
    protocol::GrblStreamSession session(std::move(*link),
                                        protocol::grbl::Streamer(program_of(lines, line_bytes), o));
    auto p = session.wait(600s);
    if (p.state != protocol::StreamState::done ||
        simulator.stats().controller.rx_overflow_bytes != 0) {
      state.SkipWithError("stream did not complete cleanly");
      return;
    }
    state.SetIterationTime(p.streaming_seconds);
    total_bytes += static_cast<double>(p.bytes_sent);
    total_lines += static_cast<double>(p.lines_acked);
    total_s += p.streaming_seconds;
  }
  state.counters["link_use_pct"] = 100.0 * total_bytes / (total_s * kBytesPerSecond);
  state.counters["lines_per_s"] = total_lines / total_s;
  state.counters["line_bytes"] = static_cast<double>(line_bytes);
  state.counters["poll_hz"] = poll_ms > 0 ? 1000.0 / poll_ms : 0.0;
  state.counters["usb_latency_ms"] = latency_ms;
}

void BM_CharacterCounting(benchmark::State& state) {
  auto bytes = static_cast<std::size_t>(state.range(0));
  stream_once(state, protocol::grbl::StreamMethod::character_counting, bytes,
              static_cast<int>(36000 / bytes), static_cast<int>(state.range(1)),
              static_cast<double>(state.range(2)));  // ~3 s of wire
}

void BM_SendAndWait(benchmark::State& state) {
  auto bytes = static_cast<std::size_t>(state.range(0));
  stream_once(state, protocol::grbl::StreamMethod::send_and_wait, bytes,
              static_cast<int>(12000 / bytes), static_cast<int>(state.range(1)),
              static_cast<double>(state.range(2)));
}

// Args: line bytes, status poll period ms (200 = the default 5 Hz; 0 = no polling), simulated
// USB-serial adapter latency ms (0 = a bare pty; 4 = a typical CH340/16U2 board).
BENCHMARK(BM_CharacterCounting)
    ->Args({20, 200, 0})
    ->Args({60, 200, 0})
    ->Args({60, 0, 0})
    ->Args({20, 200, 4})
    ->Args({60, 200, 4})
    ->UseManualTime()
    ->Iterations(1)
    ->Repetitions(3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SendAndWait)
    ->Args({20, 200, 0})
    ->Args({60, 200, 0})
    ->Args({20, 200, 4})
    ->Args({60, 200, 4})
    ->UseManualTime()
    ->Iterations(1)
    ->Repetitions(3)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
