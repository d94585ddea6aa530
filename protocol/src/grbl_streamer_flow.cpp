// Streamer, second half: sending (character counting), job answers, status-driven phases,
// operator commands and progress. See grbl_streamer.h for the contract.
#include <algorithm>
#include <cctype>
#include <utility>

#include "basso/base/grbl_codes.h"
#include "basso/protocol/grbl_realtime.h"
#include "basso/protocol/grbl_streamer.h"

namespace basso::protocol::grbl {

int Streamer::rx_capacity() const {
  return options_.rx_buffer_bytes > 0 ? options_.rx_buffer_bytes : sizes_.rx_buffer_bytes;
}

StreamFault Streamer::fault_for_line(ErrorCode code, std::string message, std::size_t index) const {
  StreamFault f;
  if (index < program_.lines.size()) {
    f.program_line = program_.lines[index].source_line;
    f.line_text = program_.lines[index].text;
  }
  f.error = Error{code, std::move(message), program_.name, static_cast<int>(f.program_line)};
  return f;
}

void Streamer::fail_with(StreamState state, ErrorCode code, std::string message,
                         bool feed_hold_first) {
  if (feed_hold_first) send_feed_hold();
  std::string where = last_acked_index_ == SIZE_MAX
                          ? std::string(" (no job line acknowledged yet)")
                          : " (last acknowledged: line " +
                                std::to_string(program_.lines[last_acked_index_].source_line) + ")";
  fault_ = fault_for_line(code, message + where, last_acked_index_);
  state_ = state;
  finished_at_ = now_;
}

void Streamer::soft_reset_now() {
  output_.push_back(realtime::soft_reset);
  ++link_sent_;
  inflight_.clear();
  inflight_bytes_ = 0;
  fail_with(StreamState::aborted, ErrorCode::cancelled,
            "aborted by the operator: feed hold, then soft reset", false);
}

void Streamer::handle_job_answer(const InFlight& entry, const Reply& reply, Clock::time_point now) {
  ++lines_acked_;
  last_job_ack_ = now;
  last_acked_index_ = entry.index;
  acked_bytes_ += entry.bytes;
  acked_seconds_ += program_.lines[entry.index].estimated_seconds;
  if (reply.kind == ReplyKind::error) {
    const auto& line = program_.lines[entry.index];
    StreamFault f =
        fault_for_line(ErrorCode::controller_error,
                       "error:" + std::to_string(reply.code) + " (" +
                           std::string(basso::grbl::error_message(reply.code)) + ") on line " +
                           std::to_string(line.source_line) + ": '" + line.text + "'",
                       entry.index);
    f.controller_code = reply.code;
    controller_errors_.push_back(f);
    // Check mode moves nothing: collect every error of the program instead of stopping.
    if (!options_.check_mode &&
        (state_ == StreamState::streaming || state_ == StreamState::holding ||
         state_ == StreamState::finishing)) {
      send_feed_hold();
      state_ = StreamState::paused_error;
      fault_ = f;
    }
  }
  finish_if_complete(now);
}

void Streamer::handle_system_answer(const Reply& reply, Clock::time_point now) {
  Phase phase = phase_;
  if (reply.kind == ReplyKind::error) {
    fail_with(StreamState::failed, ErrorCode::controller_error,
              "the controller refused basso's own command (error:" + std::to_string(reply.code) +
                  " " + std::string(basso::grbl::error_message(reply.code)) + ")",
              phase == Phase::sync);
    return;
  }
  switch (phase) {
    case Phase::info:
      phase_ = Phase::idle_check;
      request_status(now);
      break;
    case Phase::check_on:
      phase_ = Phase::none;
      state_ = StreamState::streaming;
      break;
    case Phase::sync:
      phase_ = Phase::sync_idle;
      request_status(now);
      break;
    case Phase::check_off:
      check_off_acked_ = true;  // the banner that follows ends the job
      break;
    default:
      break;
  }
}

void Streamer::handle_status(const StatusReport& status, Clock::time_point now) {
  last_status_ = status;
  status_outstanding_ = false;
  const bool idle = status.state == MachineState::idle;
  if (status.state == MachineState::hold) hold_complete_ = status.sub_state == 0;
  if (resume_pending_) {
    if (hold_complete_)
      send_cycle_start();
    else if (status.state != MachineState::hold)
      resume_pending_ = false;  // resumed otherwise
    else if (options_.status_poll_interval.count() == 0)
      request_status(now);  // no poll: ask again
  }
  if (state_ == StreamState::aborting) {
    bool stopped = idle || status.state == MachineState::alarm ||
                   status.state == MachineState::door ||
                   (status.state == MachineState::hold && status.sub_state == 0);
    if (stopped) soft_reset_now();
    return;
  }
  if (phase_ == Phase::idle_check) {
    if (status.state == MachineState::alarm) {
      fail_with(StreamState::failed, ErrorCode::controller_alarm,
                "the controller is in alarm: home it ($H) or unlock it ($X) after checking the "
                "machine, then start the job again",
                false);
    } else if (idle || (options_.check_mode && status.state == MachineState::check)) {
      if (options_.check_mode && !(status.state == MachineState::check)) {
        send_system("$C", Phase::check_on, now);
      } else {
        phase_ = Phase::none;
        state_ = StreamState::streaming;
      }
    } else {
      fail_with(StreamState::failed, ErrorCode::conflict,
                "the controller is busy (" + std::string(to_string(status.state)) +
                    "), not Idle: let it finish or reset it before starting a job",
                false);
    }
    return;
  }
  if (phase_ == Phase::sync_idle && idle) {
    phase_ = Phase::none;
    state_ = StreamState::done;
    finished_at_ = now;
  }
}

bool Streamer::try_send(std::string_view text, Origin origin, std::size_t index,
                        Clock::time_point now) {
  const std::size_t bytes = text.size() + 1;
  const bool blocking = needs_send_and_wait(text) || options_.method == StreamMethod::send_and_wait;
  if (blocking ? !inflight_.empty()
               : inflight_bytes_ + bytes > static_cast<std::size_t>(rx_capacity()))
    return false;
  note_request(now);
  output_.append(text);
  output_.push_back('\n');
  link_sent_ += bytes;
  if (origin == Origin::job) {
    if (bytes_sent_ == 0) first_job_send_ = now;
    bytes_sent_ += bytes;
  }
  inflight_.push_back({origin, index, bytes, blocking});
  inflight_bytes_ += bytes;
  return true;
}

void Streamer::send_system(std::string_view text, Phase phase, Clock::time_point now) {
  phase_ = phase;
  note_request(now);
  output_.append(text);
  output_.push_back('\n');
  link_sent_ += text.size() + 1;
  inflight_.push_back({Origin::system, 0, text.size() + 1, true});
  inflight_bytes_ += text.size() + 1;
}

void Streamer::pump(Clock::time_point now) {
  if (is_terminal(state_) || state_ == StreamState::connecting || state_ == StreamState::aborting)
    return;
  while (true) {
    if (!inflight_.empty() && inflight_.front().blocking) break;  // send-and-wait outstanding
    if (!manual_queue_.empty()) {
      manual_sent_.push_back(manual_queue_.front());
      if (!try_send(manual_queue_.front(), Origin::manual, manual_sent_.size() - 1, now)) {
        manual_sent_.pop_back();
        break;
      }
      manual_queue_.pop_front();
      continue;
    }
    if (state_ != StreamState::streaming || next_line_ >= program_.lines.size()) break;
    if (!try_send(program_.lines[next_line_].text, Origin::job, next_line_, now)) break;
    ++next_line_;
  }
  finish_if_complete(now);
}

void Streamer::finish_if_complete(Clock::time_point now) {
  if (state_ != StreamState::streaming || next_line_ < program_.lines.size() ||
      !inflight_.empty() || !manual_queue_.empty())
    return;
  if (options_.check_mode) {
    state_ = StreamState::finishing;
    send_system("$C", Phase::check_off, now);
  } else if (options_.sync_at_end) {
    state_ = StreamState::finishing;
    send_system("G4P0.01", Phase::sync, now);
  } else {
    state_ = StreamState::done;
    finished_at_ = now;
  }
}

Result<void> Streamer::hold(Clock::time_point now) {
  now_ = now;
  if (state_ != StreamState::streaming && state_ != StreamState::finishing)
    return fail(ErrorCode::conflict,
                "hold: the job is " + std::string(to_string(state_)) + ", not streaming");
  send_feed_hold();
  state_ = StreamState::holding;
  return {};
}

void Streamer::send_feed_hold() {
  output_.push_back(realtime::feed_hold);
  ++link_sent_;
  hold_complete_ = false;
  resume_pending_ = false;
}

void Streamer::send_cycle_start() {
  output_.push_back(realtime::cycle_resume);
  ++link_sent_;
  resume_pending_ = false;
}

Result<void> Streamer::resume(Clock::time_point now) {
  now_ = now;
  if (state_ != StreamState::holding && state_ != StreamState::paused_error)
    return fail(ErrorCode::conflict, "resume: the job is " + std::string(to_string(state_)) +
                                         ", not holding or paused by an error");
  // GRBL ignores a cycle start while a feed hold is still decelerating (Hold:1; protocol.c runs
  // it only once SUSPEND_HOLD_COMPLETE is set): send it now when a report has shown Hold:0, else
  // ask for a report and send it when one does (handle_status).
  if (hold_complete_) {
    send_cycle_start();
  } else {
    resume_pending_ = true;
    if (!status_outstanding_) request_status(now);
  }
  if (state_ == StreamState::paused_error) fault_.reset();
  state_ = phase_ == Phase::none ? StreamState::streaming : StreamState::finishing;
  pump(now);
  return {};
}

Result<void> Streamer::abort(Clock::time_point now) {
  now_ = now;
  if (is_terminal(state_))
    return fail(ErrorCode::conflict, "abort: the job is already " + std::string(to_string(state_)));
  if (state_ == StreamState::connecting || state_ == StreamState::preparing) {
    fail_with(StreamState::aborted, ErrorCode::cancelled,
              "aborted by the operator before the job started", false);
    return {};
  }
  if (state_ == StreamState::aborting) return {};
  send_feed_hold();
  state_ = StreamState::aborting;
  abort_deadline_ = now + options_.abort_hold_timeout;
  request_status(now);
  return {};
}

Result<void> Streamer::send_command(std::string_view line, Clock::time_point now) {
  now_ = now;
  std::string cleaned = clean_gcode_line(line);
  if (cleaned.empty()) return fail(ErrorCode::invalid_argument, "the command is empty");
  if (cleaned.size() + 1 > options_.max_line_bytes)
    return fail(ErrorCode::too_large, "the command is " + std::to_string(cleaned.size() + 1) +
                                          " bytes; GRBL takes at most " +
                                          std::to_string(options_.max_line_bytes));
  if (is_terminal(state_) || state_ == StreamState::connecting || state_ == StreamState::aborting)
    return fail(ErrorCode::conflict,
                "cannot send a command while the job is " + std::string(to_string(state_)));
  manual_queue_.push_back(std::move(cleaned));
  pump(now);
  return {};
}

Result<void> Streamer::send_realtime(char byte) {
  if (!(realtime::is_override(byte) || byte == realtime::jog_cancel ||
        byte == realtime::spindle_stop_toggle || byte == realtime::safety_door))
    return fail(
        ErrorCode::invalid_argument,
        "not an override or jog-cancel byte; use hold(), resume() and abort() for the rest");
  if (is_terminal(state_)) return fail(ErrorCode::conflict, "the job has ended");
  output_.push_back(byte);
  ++link_sent_;
  return {};
}

std::string Streamer::take_output() { return std::exchange(output_, {}); }

std::vector<ManualReply> Streamer::take_manual_replies() {
  return std::exchange(manual_replies_, {});
}

std::vector<std::string> Streamer::take_messages() { return std::exchange(messages_, {}); }

StreamProgress Streamer::progress(Clock::time_point now) const {
  StreamProgress p;
  p.state = state_;
  p.lines_total = program_.lines.size();
  p.lines_sent = next_line_;
  p.lines_acked = lines_acked_;
  p.bytes_total = program_.wire_bytes();
  p.bytes_sent = bytes_sent_;
  p.link_bytes_sent = link_sent_;
  p.link_bytes_received = link_received_;
  if (last_acked_index_ != SIZE_MAX)
    p.last_acked_source_line = program_.lines[last_acked_index_].source_line;
  auto end = is_terminal(state_) ? finished_at_ : now;
  p.elapsed_seconds = std::chrono::duration<double>(end - opened_at_).count();
  if (lines_acked_ > 0)
    p.streaming_seconds = std::chrono::duration<double>(last_job_ack_ - first_job_send_).count();
  const double total_seconds = program_.estimated_seconds();
  if (state_ == StreamState::done) {
    p.percent = 100;
    p.remaining_seconds = 0.0;
  } else if (total_seconds > 0) {
    p.percent = 100.0 * acked_seconds_ / total_seconds;
    p.remaining_seconds = total_seconds - acked_seconds_;
  } else if (p.bytes_total > 0) {
    p.percent = 100.0 * static_cast<double>(acked_bytes_) / static_cast<double>(p.bytes_total);
    if (p.percent > 0) p.remaining_seconds = p.elapsed_seconds * (100 - p.percent) / p.percent;
  }
  if (last_status_) {
    p.machine_state = std::string(to_string(last_status_->state));
    if (last_status_->sub_state >= 0)
      p.machine_state += ":" + std::to_string(last_status_->sub_state);
  }
  p.fault = fault_;
  p.controller_errors = controller_errors_;
  return p;
}

}  // namespace basso::protocol::grbl
