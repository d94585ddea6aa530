// Faults mid-stream soak (issue 18): 100 000 lines streamed over a real pty to the simulated GRBL
// controller, with seeded random faults at random points — error:N answers on random lines, reply
// bursts split in two, a slow consumer for stretches — and an operator who feed-holds at random
// moments and resumes after every hold and every rejected line. The simulator's executed record
// must be the program minus exactly the rejected lines, in order, each line once: nothing lost,
// nothing duplicated; every rejected line is answered once with its code; every pause names the
// rejected line; nothing is sent while paused.
//
// The faults after which a resume cannot be exact by design are not in the soak: an alarm or a
// controller reset fails the job (position possibly lost), and a dropped link loses the oks in
// flight, so a resume from the last acknowledged line may repeat up to an RX buffer of lines
// (docs/api.md); their reactions are held by grbl_stream_integration_test.cpp.
//
// BASSO_SOAK_LINES (default 100000) and BASSO_SOAK_SEED (default 18) change the run.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>

#include "basso/protocol/serial_port_stream.h"
#include "basso/protocol/stream_session.h"
#include "basso/sim/grbl_simulator.h"

namespace basso::protocol {
namespace {

using namespace std::chrono_literals;

std::uint64_t env_or(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

// n lines, each different (the record shows a duplicate or a gap by its text).
StreamProgram numbered_program(int n) {
  std::string text = "G21 G90\nG1 F3000\n";
  for (int i = 0; i < n - 2; ++i) {
    char line[64];
    std::snprintf(line, sizeof line, "G1 X%d.%03d Y%d\n", (i / 1000) % 100, i % 1000, i % 9);
    text += line;
  }
  return *prepare_program(text, "soak.nc");
}

TEST(GrblFaultSoak, HundredThousandLinesWithRandomFaultsAndResumesExactlyOnce) {
  const int n = static_cast<int>(env_or("BASSO_SOAK_LINES", 100000));
  std::mt19937_64 rng(env_or("BASSO_SOAK_SEED", 18));
  const StreamProgram program = numbered_program(n);
  ASSERT_EQ(program.lines.size(), static_cast<std::size_t>(n));

  // One rejected line per ~2000 on average, at seeded random lines, with varied codes.
  const int codes[] = {1, 2, 3, 20, 22, 33};
  sim::GrblFaults faults;
  std::map<int, int> rejected;  // 1-based line → code
  while (rejected.size() < static_cast<std::size_t>(std::max(1, n / 2000)))
    rejected[1 + static_cast<int>(rng() % static_cast<std::uint64_t>(n))] = codes[rng() % 6];
  for (auto [line, code] : rejected) faults.errors.push_back({line, code});

  sim::GrblSimulatorOptions o;
  o.link = sim::SimLink::pty;
  o.baud = 0;              // no wire emulation: the pty's own speed
  o.controller.speed = 0;  // instant machine
  o.faults = faults;
  sim::GrblSimulator sim(o);
  ASSERT_TRUE(sim.start());
  auto port = open_serial_port(sim.endpoint(), {.baud = 115200});
  ASSERT_TRUE(port) << port.error().to_string();
  GrblStreamSession session(std::move(*port), grbl::Streamer(program));

  int pauses = 0, holds = 0, fault_switches = 0;
  auto next_event = std::chrono::steady_clock::now() + std::chrono::milliseconds(rng() % 200);
  const auto deadline = std::chrono::steady_clock::now() + 240s;
  StreamProgress p;
  while (std::chrono::steady_clock::now() < deadline) {
    p = session.progress();
    if (is_terminal(p.state)) break;
    if (p.state == StreamState::paused_error) {
      ASSERT_TRUE(p.fault);
      const int line = static_cast<int>(p.fault->program_line);
      ASSERT_TRUE(rejected.count(line)) << "paused on line " << line << ", which was not rejected";
      EXPECT_EQ(p.fault->controller_code, rejected[line]);
      const auto sent = p.lines_sent;
      std::this_thread::sleep_for(std::chrono::milliseconds(rng() % 5));  // the operator looks
      EXPECT_EQ(session.progress().lines_sent, sent) << "sent while paused on line " << line;
      ASSERT_TRUE(session.resume());
      ++pauses;
      continue;
    }
    if (p.state == StreamState::streaming && std::chrono::steady_clock::now() >= next_event) {
      if (rng() % 2 == 0) {  // the operator holds, then resumes
        ASSERT_TRUE(session.hold());
        std::this_thread::sleep_for(std::chrono::milliseconds(1 + rng() % 10));
        // A line rejected during the hold pauses the job on its error: handled above. (One
        // rejected in the instant between this look and the resume is resumed with the hold, as
        // an operator's resume would; the controller_errors check below still counts it.)
        if (session.progress().state != StreamState::paused_error) {
          ASSERT_TRUE(session.resume());
        }
        ++holds;
      } else {  // the link changes: split reply bursts and a slow consumer, on or off
        sim::GrblFaults f = faults;
        f.split_replies = rng() % 2 == 0;
        f.slow_ms_per_line = rng() % 3 == 0 ? 0.05 : 0.0;
        sim.set_faults(f);
        ++fault_switches;
      }
      next_event = std::chrono::steady_clock::now() + std::chrono::milliseconds(rng() % 200);
    }
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_EQ(p.state, StreamState::done)
      << to_string(p.state) << " " << (p.fault ? p.fault->error.to_string() : "");

  std::vector<std::string> expected;
  for (std::size_t i = 0; i < program.lines.size(); ++i)
    if (!rejected.count(static_cast<int>(i + 1))) expected.push_back(program.lines[i].text);
  expected.emplace_back("G4P0.01");  // the end-of-job sync
  const auto executed = sim.executed_lines();
  // The first difference, if any, says where a line was lost or repeated.
  std::size_t first = 0;
  while (first < std::min(executed.size(), expected.size()) && executed[first] == expected[first])
    ++first;
  EXPECT_EQ(executed.size(), expected.size());
  EXPECT_EQ(first, expected.size())
      << "first difference at record entry " << first << ": "
      << (first < executed.size() ? executed[first] : "(end)") << " vs "
      << (first < expected.size() ? expected[first] : "(end)");
  // Every rejected line answered once, in order, with its code; each seen as a pause (at most
  // one rejected the instant a hold was resumed is resumed with it).
  ASSERT_EQ(p.controller_errors.size(), rejected.size());
  auto expected_error = rejected.begin();
  for (const StreamFault& f : p.controller_errors) {
    EXPECT_EQ(static_cast<int>(f.program_line), expected_error->first);
    EXPECT_EQ(f.controller_code, expected_error->second);
    ++expected_error;
  }
  EXPECT_LE(pauses, static_cast<int>(rejected.size()));
  EXPECT_GE(pauses, static_cast<int>(rejected.size()) - 1);
  EXPECT_EQ(p.lines_acked, static_cast<std::size_t>(n));
  EXPECT_EQ(p.last_acked_source_line, program.lines.back().source_line);
  std::printf(
      "[soak] %d lines over a pty: %zu rejected and resumed, %d holds, %d link changes; "
      "%zu executed, %.1f s streaming\n",
      n, rejected.size(), holds, fault_switches, executed.size(), p.streaming_seconds);
}

}  // namespace
}  // namespace basso::protocol
