#include "basso/protocol/grbl_streamer.h"

#include <algorithm>
#include <cctype>
#include <utility>

#include "basso/base/grbl_codes.h"
#include "basso/protocol/grbl_realtime.h"

namespace basso::protocol::grbl {
namespace {

std::string seconds_text(std::chrono::milliseconds ms) {
  return std::to_string(ms.count() / 1000) + "." + std::to_string((ms.count() % 1000) / 100) + " s";
}

}  // namespace

bool needs_send_and_wait(std::string_view line) {
  if (line.starts_with("$")) return !line.starts_with("$J=");
  // EEPROM writes by G-code: G10 L2/L20 (coordinate systems), G28.1 / G30.1 (stored positions).
  auto has_word = [&](std::string_view word) {
    for (std::size_t at = line.find(word); at != std::string_view::npos;
         at = line.find(word, at + 1)) {
      std::size_t end = at + word.size();
      if (end == line.size() ||
          !(std::isdigit(static_cast<unsigned char>(line[end])) || line[end] == '.'))
        return true;
    }
    return false;
  };
  return has_word("G10") || has_word("G28.1") || has_word("G30.1");
}

Streamer::Streamer(StreamProgram program, StreamerOptions options)
    : program_(std::move(program)), options_(options) {}

void Streamer::on_open(Clock::time_point now) {
  now_ = opened_at_ = last_rx_ = now;
  state_ = StreamState::connecting;
  banner_deadline_ = now + options_.banner_timeout;
  next_poll_ = now;
}

void Streamer::on_bytes(std::string_view bytes, Clock::time_point now) {
  now_ = now;
  link_received_ += bytes.size();
  last_rx_ = now;
  for (char c : bytes) {
    if (c == '\n') {
      std::string line = std::move(rx_partial_);
      rx_partial_.clear();
      handle_line(line, now);
    } else if (c != '\r') {
      rx_partial_.push_back(c);
      if (rx_partial_.size() > 256) {  // no GRBL reply is this long: garbage or wrong baud
        std::string line = std::move(rx_partial_);
        rx_partial_.clear();
        handle_line(line, now);
      }
    }
  }
  pump(now);
}

void Streamer::on_disconnected(const Error& why, Clock::time_point now) {
  now_ = now;
  if (is_terminal(state_)) return;
  if (state_ == StreamState::aborting) {
    fail_with(
        StreamState::aborted, ErrorCode::cancelled,
        "aborted by the operator; the link dropped before the soft reset (" + why.message + ")",
        false);
    return;
  }
  fail_with(StreamState::interrupted, ErrorCode::connection_lost,
            "the link to the controller dropped (" + why.message + "); the job is interrupted",
            false);
}

void Streamer::tick(Clock::time_point now) {
  now_ = now;
  if (is_terminal(state_)) return;
  if (state_ == StreamState::connecting) {
    if (now < banner_deadline_) return;
    if (!reset_sent_for_banner_) {  // no DTR reset on this link? ask for the banner once
      reset_sent_for_banner_ = true;
      output_.push_back(realtime::soft_reset);
      ++link_sent_;
      banner_deadline_ = now + options_.banner_timeout;
      return;
    }
    if (!foreign_text_.empty()) {
      fail_with(StreamState::failed, ErrorCode::protocol_error,
                "something other than GRBL 1.1 answers (wrong port or baud rate?): '" +
                    foreign_text_ + "'",
                false);
    } else {
      fail_with(StreamState::failed, ErrorCode::timeout,
                "no GRBL banner within " + seconds_text(options_.banner_timeout) +
                    " of opening, nor after a soft reset: is a GRBL controller on this link?",
                false);
    }
    return;
  }
  if (state_ == StreamState::aborting && now >= abort_deadline_) {
    soft_reset_now();
    return;
  }
  if (outstanding() && now - std::max(last_rx_, waiting_since_) >= options_.reply_timeout) {
    fail_with(StreamState::interrupted, ErrorCode::timeout,
              "the controller stopped answering: nothing received for " +
                  seconds_text(options_.reply_timeout) + "; feed hold sent",
              true);
    return;
  }
  if (options_.status_poll_interval.count() > 0 && now >= next_poll_) {
    request_status(now);
    next_poll_ = now + options_.status_poll_interval;
  }
  pump(now);
}

Clock::time_point Streamer::next_wakeup() const {
  if (is_terminal(state_)) return Clock::time_point::max();
  if (state_ == StreamState::connecting) return banner_deadline_;
  Clock::time_point t = Clock::time_point::max();
  if (options_.status_poll_interval.count() > 0) t = std::min(t, next_poll_);
  if (outstanding()) t = std::min(t, std::max(last_rx_, waiting_since_) + options_.reply_timeout);
  if (state_ == StreamState::aborting) t = std::min(t, abort_deadline_);
  return t;
}

void Streamer::note_request(Clock::time_point now) {
  if (!outstanding()) waiting_since_ = now;
}

void Streamer::request_status(Clock::time_point now) {
  note_request(now);
  status_outstanding_ = true;
  output_.push_back(realtime::status_query);
  ++link_sent_;
}

void Streamer::handle_line(std::string_view line, Clock::time_point now) {
  if (is_terminal(state_)) return;
  Reply reply = parse_reply(line);
  switch (reply.kind) {
    case ReplyKind::empty:
      return;
    case ReplyKind::banner:
      handle_banner(reply, now);
      return;
    case ReplyKind::ok:
    case ReplyKind::error:
      handle_answer(reply, now);
      return;
    case ReplyKind::alarm:
      messages_.push_back(reply.text + " (" + std::string(basso::grbl::alarm_message(reply.code)) +
                          ")");
      if (state_ == StreamState::aborting) return;
      fail_with(StreamState::failed, ErrorCode::controller_alarm,
                "ALARM:" + std::to_string(reply.code) + " (" +
                    std::string(basso::grbl::alarm_message(reply.code)) +
                    "): the job failed and the machine position is possibly lost — check the "
                    "machine, then unlock ($X) or re-home ($H) before running anything",
                false);
      return;
    case ReplyKind::status:
      handle_status(reply.status, now);
      return;
    case ReplyKind::message:
      if (reply.message_tag == "OPT") {
        if (auto sizes = parse_opt_message(reply.message_body)) {
          sizes_ = *sizes;
          sizes_from_controller_ = true;
        }
      }
      [[fallthrough]];
    case ReplyKind::setting:
    case ReplyKind::startup_line:
      if (!inflight_.empty() && inflight_.front().origin == Origin::manual)
        pending_lines_for_manual_.push_back(reply.text);
      else if (reply.kind != ReplyKind::setting &&
               (inflight_.empty() || inflight_.front().origin != Origin::system))
        messages_.push_back(reply.text);  // answers to the streamer's own $I/$C stay quiet
      return;
    case ReplyKind::unknown:
      if (state_ == StreamState::connecting) {
        if (foreign_text_.size() < 120)
          foreign_text_ += (foreign_text_.empty() ? "" : " | ") + reply.text;
        return;
      }
      fail_with(StreamState::failed, ErrorCode::protocol_error,
                "unreadable reply '" + reply.text +
                    "' from the controller: acknowledgements can no longer be counted safely; "
                    "feed hold sent",
                true);
      return;
  }
}

void Streamer::handle_banner(const Reply& reply, Clock::time_point now) {
  if (state_ == StreamState::connecting) {
    if (!reply.version.starts_with("1.1")) {
      fail_with(StreamState::failed, ErrorCode::unsupported,
                "the controller says '" + reply.text + "': basso streams to GRBL 1.1 only", false);
      return;
    }
    banner_ = reply.text;
    state_ = StreamState::preparing;
    send_system("$I", Phase::info, now);
    return;
  }
  if (phase_ == Phase::check_off) {  // leaving check mode resets GRBL: the expected end
    inflight_.clear();
    inflight_bytes_ = 0;
    phase_ = Phase::none;
    state_ = StreamState::done;
    finished_at_ = now;
    return;
  }
  fail_with(StreamState::failed, ErrorCode::controller_alarm,
            "the controller reset itself mid-job (it printed '" + reply.text +
                "'): the job failed and the machine position is possibly lost",
            false);
}

void Streamer::handle_answer(const Reply& reply, Clock::time_point now) {
  if (inflight_.empty()) {
    if (state_ == StreamState::connecting) return;  // a stale answer from before we opened
    fail_with(StreamState::failed, ErrorCode::protocol_error,
              "the controller answered '" + reply.text +
                  "' with no line outstanding: the acknowledgement count is broken; feed hold sent",
              true);
    return;
  }
  InFlight entry = inflight_.front();
  inflight_.pop_front();
  inflight_bytes_ -= entry.bytes;
  switch (entry.origin) {
    case Origin::job:
      handle_job_answer(entry, reply, now);
      break;
    case Origin::manual:
      manual_replies_.push_back({manual_sent_[entry.index], reply.kind == ReplyKind::ok, reply.code,
                                 std::move(pending_lines_for_manual_)});
      pending_lines_for_manual_.clear();
      break;
    case Origin::system:
      handle_system_answer(reply, now);
      break;
  }
}

}  // namespace basso::protocol::grbl
