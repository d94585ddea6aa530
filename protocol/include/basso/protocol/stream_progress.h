#pragma once
// What any streamer (GRBL serial, Modbus ring) tells the outside world about a job: its state,
// counters, estimated percent/remaining time, and — when it stopped — why. Shared by the GRBL and
// Modbus streamers, the stream session driver, the CLI and the daemon.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "basso/base/error.h"

namespace basso::protocol {

enum class StreamState {
  connecting,    // link open, waiting for the controller to introduce itself (GRBL banner)
  preparing,     // asking buffer sizes, checking the machine is idle, entering check mode
  streaming,     // sending job lines
  holding,       // operator feed hold: nothing sent, motion paused; resume() or abort()
  paused_error,  // the controller rejected a line (error:N): feed hold; operator resumes or aborts
  finishing,     // all lines sent; waiting for the last acks and the machine to go idle
  aborting,      // operator abort: feed hold sent, waiting for the stop before the soft reset
  done,          // every line acknowledged and the machine idle
  failed,        // alarm, controller reset or protocol violation — position possibly lost
  interrupted,   // link dropped or controller stopped answering; last acknowledged line recorded
  aborted,       // stopped by the operator
};

std::string_view to_string(StreamState state);
// done, failed, interrupted and aborted are final: a streamer never leaves them on its own.
bool is_terminal(StreamState state);

// Why a job stopped or paused.
struct StreamFault {
  Error error;                   // code + message; error.line = program source line (0 = none)
  std::size_t program_line = 0;  // source line of the offending/last line, 0 = none
  std::string line_text;         // the text of that line as sent
  int controller_code = 0;       // N of error:N / ALARM:N, 0 = none
};

struct StreamProgress {
  StreamState state = StreamState::connecting;
  std::size_t lines_total = 0;
  std::size_t lines_sent = 0;
  std::size_t lines_acked = 0;        // ok or error received
  std::uint64_t bytes_total = 0;      // program bytes on the wire (lines + '\n')
  std::uint64_t bytes_sent = 0;       // program bytes sent
  std::uint64_t link_bytes_sent = 0;  // everything written: program, polls, system commands
  std::uint64_t link_bytes_received = 0;
  std::size_t last_acked_source_line = 0;   // source line of the last acknowledged job line
  double percent = 0;                       // 0..100, by estimated time when given, else by bytes
  std::optional<double> remaining_seconds;  // nullopt until it can be estimated
  double elapsed_seconds = 0;               // since the link opened
  double streaming_seconds = 0;             // first job byte sent → last job line acknowledged
  std::string machine_state;                // from the last status report, e.g. "Run", "Hold:0"
  std::optional<StreamFault> fault;         // set in paused_error, failed, interrupted, aborted
  std::vector<StreamFault> controller_errors;  // every error:N of this job, in order
};

}  // namespace basso::protocol
