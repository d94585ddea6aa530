#pragma once
// The Modbus line streamer: a pure state machine over the basso line-streaming register map
// (modbus_register_map.h, docs/modbus.md). It owns no socket, thread or clock: the caller asks
// next_request() what to write (always followed by a status read), performs it, and feeds the
// decoded status back with on_status(). ModbusMaster (modbus_master.h) is that caller over
// libmodbus; tests drive it directly.
//
// Idempotence: every request starts at the first line the controller has not taken (its
// next_sequence) and writes at most free_slots lines. A retry after a lost response therefore
// re-writes lines that were either taken (the controller ignores sequences it already took) or
// still pending (the same text into the same slot) — a lost response never duplicates or skips
// a line. Commands carry their own sequence number and are executed once per new number.
//
// Safety (as the GRBL streamer): a line the controller rejects (state error) → paused_error with
// the program line named; nothing more is sent until continue_after_error() or abort(). Alarm,
// a controller reset not asked for, or a status that breaks the protocol → failed. The streamer
// never resumes on its own.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "basso/base/error.h"
#include "basso/protocol/modbus_register_map.h"
#include "basso/protocol/stream_program.h"
#include "basso/protocol/stream_progress.h"

namespace basso::protocol::modbus {

struct ModbusStreamOptions {
  // Most lines written in one transaction, 1..8 (default 8). Each line but the last costs a whole
  // 42-register slot and the last only 2 + ceil(length/2), so FC23's 121 registers carry 2 long
  // (80-char) or 3 short (<= 70-char) lines.
  int max_lines_per_write = 8;
  // true: one FC23 round trip writes the lines and reads the status back (default);
  // false: FC16 write, then FC03 read (for controllers without function 23).
  bool write_and_read = true;
};

// What to do next on the link: write `registers` at `write_address` (none: read only), then read
// the status block (holding 0..31).
struct ModbusRequest {
  std::uint16_t write_address = 0;
  std::vector<std::uint16_t> registers;     // empty = a status read only
  std::size_t first_line = 0;               // index into program().lines of the first line carried
  std::size_t line_count = 0;               // lines carried (0 for status reads and commands)
  CommandCode command = CommandCode::none;  // set when this writes the command register
  bool read_only() const { return registers.empty(); }
};

class ModbusStreamer {
 public:
  // Lines longer than a slot (80 characters) are refused by prepare_program(..., 81).
  ModbusStreamer(StreamProgram program, ModbusStreamOptions options = {});

  // --- link ---------------------------------------------------------------------------------
  ModbusRequest next_request() const;
  // The request was performed (write accepted) and this status read back. A status that breaks
  // the protocol moves the job to failed and is returned as the error.
  Result<void> on_status(const ModbusStatus& status);
  // The request was written (its response may still be lost): counts lines/bytes sent.
  void on_written(const ModbusRequest& request);
  // The link is gone for good (retries exhausted): the job is interrupted.
  void on_link_lost(const Error& why);
  // The controller refused a request with an exception that is not back-pressure (illegal
  // address, illegal value, device failure): the job failed.
  void on_refused(const Error& why);

  // --- operator -----------------------------------------------------------------------------
  void hold();                  // feed hold (lines keep filling the ring; nothing executes)
  void resume();                // cycle start after hold
  void continue_after_error();  // in paused_error: skip the failed line and go on
  void abort();                 // soft reset: the controller drops queued lines; job aborted

  // --- results ------------------------------------------------------------------------------
  StreamState state() const { return progress_.state; }
  bool finished() const { return is_terminal(progress_.state); }
  const StreamProgress& progress() const { return progress_; }
  const StreamProgram& program() const { return program_; }
  const ModbusStatus& last_status() const { return status_; }
  std::size_t lines_executed() const { return lines_executed_; }
  std::uint64_t lines_rewritten() const { return lines_rewritten_; }  // retries, window overlap
  std::uint16_t base_sequence() const { return base_sequence_; }

 private:
  struct PendingCommand {
    std::uint16_t sequence;
    CommandCode code;
  };
  Result<void> start(const ModbusStatus& status);
  Result<void> track_taken(const ModbusStatus& status);
  void track_commands(const ModbusStatus& status);
  void track_state(const ModbusStatus& status);
  ModbusRequest line_request() const;
  void queue_command(CommandCode code);
  void set_fault(StreamState state, ErrorCode code, std::string message, std::size_t line_index,
                 int controller_code);
  Result<void> protocol_failure(std::string message);

  StreamProgram program_;
  ModbusStreamOptions options_;
  StreamProgress progress_;
  ModbusStatus status_;
  bool started_ = false;
  std::uint16_t base_sequence_ = 0;  // sequence of program line 0
  std::uint32_t base_executed_ = 0;  // controller's executed counter at start
  std::uint16_t reset_count_ = 0;    // controller's reset counter at start (or after our reset)
  std::size_t taken_ = 0;            // lines the controller has taken (= acknowledged)
  std::size_t written_through_ = 0;  // lines written at least once
  std::size_t lines_executed_ = 0;
  std::uint64_t lines_rewritten_ = 0;
  std::uint16_t next_command_sequence_ = 1;
  std::deque<PendingCommand> commands_;
  bool operator_hold_ = false;
  bool aborting_ = false;
};

}  // namespace basso::protocol::modbus
