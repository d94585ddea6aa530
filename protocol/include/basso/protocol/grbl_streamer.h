#pragma once
// The GRBL 1.1 streamer: a pure state machine. The caller (StreamSession, tests) feeds it bytes
// received and the current time, drains take_output() to the link, and calls tick() by
// next_wakeup(). It owns no socket, thread or clock.
//
// Method (grbl/doc/script/stream.py, "character counting"): remember the byte length of every
// line sent and not yet answered; send the next line only while the sum fits in the controller's
// RX buffer (from `$I` [OPT:..,blocks,rx], else 128 bytes). Every ok/error answers the OLDEST
// outstanding line — job lines, the operator's manual commands and the streamer's own `$I`, `$C`,
// `G4 P0.01` share one queue, so no ok is ever credited to the wrong sender. `$` commands (EEPROM
// writes, $X, $H, ...) and G10/G28.1/G30.1 go send-and-wait: sent only onto an empty queue, and
// nothing follows until they are answered (grbl wiki: EEPROM writes stall the serial RX).
//
// Safety: error:N → feed hold at once, stop sending, paused_error until the operator calls
// resume() (cycle start, continue with the next line) or abort(). ALARM:N, a banner mid-job or a
// reply that cannot be parsed → failed. on_disconnected() or silence past reply_timeout →
// interrupted. The streamer never resumes on its own.

#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "basso/base/clock.h"
#include "basso/base/error.h"
#include "basso/protocol/grbl_reply.h"
#include "basso/protocol/stream_program.h"
#include "basso/protocol/stream_progress.h"

namespace basso::protocol::grbl {

enum class StreamMethod {
  character_counting,  // fill the RX buffer (fast; the default)
  send_and_wait,       // one line at a time, next only after its ok (slow; for contrast/debug)
};

struct StreamerOptions {
  StreamMethod method = StreamMethod::character_counting;
  // Stream through `$C` (GRBL check mode): the controller parses every line without moving.
  // error:N answers do not pause the job then: all are collected (progress.controller_errors)
  // and the job still ends `done`.
  bool check_mode = false;
  // `?` poll period; 200 ms = 5 Hz (GRBL's advice: at most 5–10 Hz). 0 disables polling — then
  // set reply_timeout above the longest move, since oks may legitimately take that long.
  std::chrono::milliseconds status_poll_interval{200};
  // How long to wait for the banner after opening (an Arduino needs ~1–2 s to boot after the
  // DTR reset). Past it a soft reset is sent once to ask for the banner, then it fails.
  std::chrono::milliseconds banner_timeout{2500};
  // No byte at all from the controller for this long while a reply is due → interrupted.
  std::chrono::milliseconds reply_timeout{5000};
  // On abort: wait this long for the feed hold to finish (Hold:0/Idle) before the soft reset.
  std::chrono::milliseconds abort_hold_timeout{1500};
  // RX buffer bytes to count against; 0 = learn from `$I`, else 128.
  int rx_buffer_bytes = 0;
  // Longest line accepted, counting its '\n' (GRBL LINE_BUFFER_SIZE = 80).
  std::size_t max_line_bytes = 80;
  // Send `G4 P0.01` after the last line and wait for its ok and an Idle report before `done`.
  bool sync_at_end = true;
};

// The outcome of a command the operator sent by hand (send_command()).
struct ManualReply {
  std::string command;
  bool ok = false;  // false: error:N
  int error_code = 0;
  std::vector<std::string> lines;  // everything the controller printed for it ([..], $N=..)
};

class Streamer {
 public:
  Streamer(StreamProgram program, StreamerOptions options = {});

  // --- inputs -------------------------------------------------------------------------------
  void on_open(Clock::time_point now);  // link is up; start waiting banner
  void on_bytes(std::string_view bytes, Clock::time_point now);
  void on_disconnected(const Error& why, Clock::time_point now);
  void tick(Clock::time_point now);  // timers: polls, timeouts

  // --- operator -----------------------------------------------------------------------------
  // Feed hold and stop sending (streaming → holding). conflict in other states.
  Result<void> hold(Clock::time_point now);
  // Cycle start: holding → streaming, or paused_error → streaming with the line after the error.
  // The `~` goes out once a status report shows the hold complete (Hold:0): GRBL ignores it while
  // the hold still decelerates (Hold:1), so it may wait for the next report.
  Result<void> resume(Clock::time_point now);
  // Feed hold, wait for the stop, soft reset → aborted. From any non-final state.
  Result<void> abort(Clock::time_point now);
  // Queues a manual line (MDI) in the same queue as the job; too_large over max_line_bytes.
  Result<void> send_command(std::string_view line, Clock::time_point now);
  // A real-time byte: overrides 0x90–0x9D, jog cancel 0x85, `!`, `~`. invalid_argument otherwise.
  Result<void> send_realtime(char byte);

  // --- outputs ------------------------------------------------------------------------------
  std::string take_output();              // bytes to write to the link now
  Clock::time_point next_wakeup() const;  // call tick() no later than this
  StreamState state() const { return state_; }
  StreamProgress progress(Clock::time_point now) const;
  const std::optional<StatusReport>& last_status() const { return last_status_; }
  BufferSizes buffer_sizes() const { return sizes_; }
  std::vector<ManualReply> take_manual_replies();
  // Controller messages worth showing ([MSG:..], ALARM text, ...), drained.
  std::vector<std::string> take_messages();
  const std::string& banner() const { return banner_; }

 private:
  enum class Origin { job, manual, system };
  enum class Phase { none, info, idle_check, check_on, sync, sync_idle, check_off };
  struct InFlight {
    Origin origin;
    std::size_t index;  // program line index (job) or manual index
    std::size_t bytes;
    bool blocking;  // send-and-wait: nothing else sent until answered
  };

  void handle_line(std::string_view line, Clock::time_point now);
  void handle_answer(const Reply& reply, Clock::time_point now);
  void handle_job_answer(const InFlight& entry, const Reply& reply, Clock::time_point now);
  void handle_system_answer(const Reply& reply, Clock::time_point now);
  void handle_status(const StatusReport& status, Clock::time_point now);
  void handle_banner(const Reply& reply, Clock::time_point now);
  void pump(Clock::time_point now);
  bool try_send(std::string_view text, Origin origin, std::size_t index, Clock::time_point now);
  void send_system(std::string_view text, Phase phase, Clock::time_point now);
  void request_status(Clock::time_point now);
  void finish_if_complete(Clock::time_point now);
  void fail_with(StreamState state, ErrorCode code, std::string message, bool feed_hold_first);
  void soft_reset_now();
  StreamFault fault_for_line(ErrorCode code, std::string message, std::size_t index) const;
  bool outstanding() const { return !inflight_.empty() || status_outstanding_; }
  void send_feed_hold();    // `!`: the hold is not complete until a report says Hold:0
  void send_cycle_start();  // `~`
  void note_request(Clock::time_point now);
  int rx_capacity() const;

  StreamProgram program_;
  StreamerOptions options_;
  StreamState state_ = StreamState::connecting;
  Phase phase_ = Phase::none;
  BufferSizes sizes_{};
  bool sizes_from_controller_ = false;

  std::deque<InFlight> inflight_;
  std::size_t inflight_bytes_ = 0;
  std::size_t next_line_ = 0;  // next program line to send
  std::size_t lines_acked_ = 0;
  std::uint64_t bytes_sent_ = 0;
  std::uint64_t link_sent_ = 0, link_received_ = 0;
  std::size_t last_acked_index_ = SIZE_MAX;
  std::deque<std::string> manual_queue_;
  std::vector<std::string> manual_sent_;
  std::vector<ManualReply> manual_replies_;
  std::vector<std::string> messages_;
  std::vector<std::string> pending_lines_for_manual_;  // output printed before the manual ok

  std::string rx_partial_;
  std::string output_;
  std::string banner_;
  std::string foreign_text_;  // what answered instead of a banner
  bool reset_sent_for_banner_ = false;
  std::optional<StatusReport> last_status_;
  bool status_outstanding_ = false;
  bool hold_complete_ = false;   // a report since the last feed hold said Hold:0
  bool resume_pending_ = false;  // resume() asked for a cycle start not yet sent

  Clock::time_point now_{};  // time of the latest input, for fail_with()
  Clock::time_point opened_at_{};
  Clock::time_point last_rx_{};
  Clock::time_point waiting_since_{};
  Clock::time_point next_poll_{};
  Clock::time_point banner_deadline_{};
  Clock::time_point abort_deadline_{};
  Clock::time_point finished_at_{};
  Clock::time_point first_job_send_{};
  Clock::time_point last_job_ack_{};
  bool check_off_acked_ = false;

  std::optional<StreamFault> fault_;
  std::vector<StreamFault> controller_errors_;
  double acked_seconds_ = 0;
  std::uint64_t acked_bytes_ = 0;
};

// True for lines GRBL must not receive while other lines are still buffered: `$` system and
// settings commands except jogging (`$J=`), and the EEPROM-writing G10 L2/L20, G28.1, G30.1.
bool needs_send_and_wait(std::string_view cleaned_line);

}  // namespace basso::protocol::grbl
