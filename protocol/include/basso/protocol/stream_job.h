#pragma once
// StreamJob: the link-independent face of a running stream, whatever the controller speaks. The
// GRBL session (stream_session.h) and the Modbus session (modbus_stream_session.h) implement it;
// `basso stream` and the daemon's machine runner drive every job through it alone.
//
// Contract: every call is thread-safe. The job runs on the session's own thread from
// construction until it reaches a final state (is_terminal); nothing an implementation does
// resumes a hold or a controller error on its own.

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

#include "basso/base/error.h"
#include "basso/protocol/stream_progress.h"

namespace basso::protocol {

class StreamJob {
 public:
  virtual ~StreamJob() = default;
  virtual Result<void> hold() = 0;
  virtual Result<void> resume() = 0;  // also "continue with the next line" after paused_error
  virtual Result<void> abort() = 0;   // feed hold, then the controller's reset
  // A manual line / a real-time byte (overrides); `unsupported` where the protocol has none.
  virtual Result<void> send_command(std::string_view line) = 0;
  virtual Result<void> send_realtime(char byte) = 0;
  virtual StreamProgress progress() const = 0;
  // Blocks until the job is in a final state or `timeout` passes; returns the latest snapshot.
  virtual StreamProgress wait(std::chrono::milliseconds timeout) = 0;
  // Controller messages ([MSG:..], ALARM text, link notes) since the last call.
  virtual std::vector<std::string> take_messages() = 0;
  // "tcp 127.0.0.1:2300", "/dev/ttyUSB0 @ 115200", "modbus-tcp 127.0.0.1:1502 unit 1".
  virtual std::string link_description() const = 0;
};

}  // namespace basso::protocol
