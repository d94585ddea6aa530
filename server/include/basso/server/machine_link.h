#pragma once
// The machine seam: one MachineLink per configured machine streams one program at a time and
// reports progress. A link hands back a protocol::StreamJob for each program (open_stream) —
// a GrblStreamSession over a ByteStream (the in-process simulated GRBL controller for transport
// "sim", serial or TCP) or a ModbusStreamSession (modbus-tcp / modbus-rtu, modbus_link.h) — and
// stream() is the daemon's one driver loop over it, whatever the protocol.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "basso/base/error.h"
#include "basso/protocol/stream_job.h"
#include "basso/server/config.h"

namespace basso::server {

// Operator requests delivered to a running stream (thread-safe mailbox).
class StreamCommands {
 public:
  // hold, resume, abort; then GRBL's real-time overrides (0x90–0x97): feed +10 %, -10 %,
  // back to 100 %; rapids at 100, 50 or 25 %. A link without overrides ignores the last six.
  enum class Kind {
    hold,
    resume,
    abort,
    feed_plus_10,
    feed_minus_10,
    feed_100,
    rapid_100,
    rapid_50,
    rapid_25
  };
  void post(Kind k) {
    std::lock_guard lock(mutex_);
    pending_.push_back(k);
  }
  std::vector<Kind> take() {
    std::lock_guard lock(mutex_);
    return std::exchange(pending_, {});
  }

 private:
  std::mutex mutex_;
  std::vector<Kind> pending_;
};

struct LinkProgress {
  std::int64_t lines_total = 0, lines_sent = 0, lines_acked = 0;
  std::int64_t last_acked_source_line = 0;  // line number in the streamed text
  std::uint64_t bytes_sent = 0;
  double percent = 0.0;
  std::optional<double> remaining_seconds;
  std::string machine_state;  // "Run", "Hold:0", ...
  // The controller rejected a line (GRBL error:N): the streamer holds and waits for resume or
  // abort. `fault` says which line and why.
  bool paused_by_error = false;
  std::optional<Error> fault;
};

enum class StreamEnd { done, failed, aborted, interrupted };

struct StreamOutcome {
  StreamEnd end = StreamEnd::done;
  LinkProgress progress;
  std::optional<Error> error;
};

// What GET /api/machines/{name} shows besides the config.
struct MachineStatus {
  std::string link = "idle";            // "idle" (not connected), "connected", "streaming", "error"
  std::string controller_state;         // last status report state, "" unknown
  double x_mm = 0, y_mm = 0, z_mm = 0;  // last reported work position
  std::string last_error;
  // The last status report in full (GRBL `<..|MPos|WPos|WCO|FS|Ov>`, or the Modbus status
  // block). Unknown fields stay nullopt. GRBL sends one of MPos/WPos (mask $10) and WCO only every
  // 10-30 reports: the other position is derived with the last WCO seen (WPos = MPos - WCO).
  // x/y/z_mm above is the work position, or the machine position while no WCO is known (a
  // Modbus controller reports only its machine position).
  std::optional<std::array<double, 3>> machine_position_mm;
  std::optional<std::array<double, 3>> work_position_mm;
  std::optional<double> feed_mm_per_min;                // current feed, mm/min
  std::optional<double> spindle_rpm;                    // current spindle speed, rpm
  std::optional<std::array<int, 3>> overrides_percent;  // feed, rapid, spindle override, %
};

class MachineLink {
 public:
  virtual ~MachineLink() = default;
  // Connects and starts streaming `program_text` (G-code, one command a line); the job runs on
  // its own thread until it is final. The returned job keeps status() up to date each time its
  // progress is read. One job at a time per link.
  virtual Result<std::unique_ptr<protocol::StreamJob>> open_stream(
      const std::string& program_text) = 0;
  virtual MachineStatus status() const = 0;
  // For tests: the lines the (simulated) controller executed in order; empty for real links.
  virtual std::vector<std::string> executed_lines() const { return {}; }

  // The driver loop: opens a stream, applies `commands` (hold → hold(), resume → resume(), also
  // after a rejected line; abort → abort()), calls `on_progress` about every 50 ms from the
  // calling thread (throttling further is the caller's business) and blocks until the job ends.
  StreamOutcome stream(const std::string& program_text, StreamCommands& commands,
                       const std::function<void(const LinkProgress&)>& on_progress);
};

using LinkFactory = std::function<Result<std::unique_ptr<MachineLink>>(const MachineConfig&)>;

// The real factory: sim → the in-process simulated GRBL; serial/tcp → GRBL over that transport;
// modbus-tcp/modbus-rtu → the protocol library's Modbus master (docs/modbus.md).
Result<std::unique_ptr<MachineLink>> make_machine_link(const MachineConfig& machine);

}  // namespace basso::server
