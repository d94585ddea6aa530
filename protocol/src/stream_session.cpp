#include "basso/protocol/stream_session.h"

#include <algorithm>
#include <array>
#include <utility>

namespace basso::protocol {
namespace {

constexpr auto kMaxReadWait = std::chrono::milliseconds(5);  // operator calls wait at most this
constexpr auto kWriteTimeout = std::chrono::seconds(2);

}  // namespace

const Clock& GrblStreamSession::default_clock() {
  static const SteadyClock clock;
  return clock;
}

GrblStreamSession::GrblStreamSession(std::unique_ptr<ByteStream> link, grbl::Streamer streamer,
                                     const Clock& clock)
    : link_(std::move(link)),
      description_(link_->describe()),
      clock_(clock),
      streamer_(std::move(streamer)) {
  streamer_.on_open(clock_.now());
  thread_ = std::thread([this] { run(); });
}

GrblStreamSession::~GrblStreamSession() {
  {
    std::lock_guard lock(mutex_);
    if (!is_terminal(streamer_.state())) (void)streamer_.abort(clock_.now());
  }
  // Give an abort the time to feed-hold and soft-reset; then stop regardless.
  wait(std::chrono::seconds(3));
  {
    std::lock_guard lock(mutex_);
    stop_requested_ = true;
  }
  thread_.join();
}

bool GrblStreamSession::write_pending(std::string& out) {
  if (out.empty()) return true;
  auto written = link_->write(std::as_bytes(std::span(out)), kWriteTimeout);
  out.clear();
  if (written) return true;
  std::lock_guard lock(mutex_);
  streamer_.on_disconnected(written.error(), clock_.now());
  return false;
}

void GrblStreamSession::run() {
  std::array<std::byte, 1024> buffer{};
  std::string out;
  while (true) {
    std::chrono::milliseconds wait_ms{0};
    {
      std::lock_guard lock(mutex_);
      if (stop_requested_) break;
      auto now = clock_.now();
      streamer_.tick(now);
      out = streamer_.take_output();
      for (auto& m : streamer_.take_messages()) messages_.push_back(std::move(m));
      if (is_terminal(streamer_.state())) {
        finished_cv_.notify_all();
        if (out.empty()) break;
      }
      auto until = streamer_.next_wakeup() - now;
      wait_ms = std::clamp(std::chrono::duration_cast<std::chrono::milliseconds>(until),
                           std::chrono::milliseconds(1), kMaxReadWait);
    }
    if (!write_pending(out)) continue;
    {
      std::lock_guard lock(mutex_);
      if (is_terminal(streamer_.state())) break;
    }
    auto got = link_->read(buffer, wait_ms);
    {
      std::lock_guard lock(mutex_);
      if (!got) {
        streamer_.on_disconnected(got.error(), clock_.now());
      } else if (*got > 0) {
        streamer_.on_bytes(std::string_view(reinterpret_cast<const char*>(buffer.data()), *got),
                           clock_.now());
        out = streamer_.take_output();
      }
    }
    // Write what the replies released (the next lines) at once: this turnaround latency is what
    // decides link utilisation.
    write_pending(out);
  }
  // Close from the I/O thread, the only one that ever ran the link's io_context.
  link_->close();
  std::lock_guard lock(mutex_);
  finished_cv_.notify_all();
}

Result<void> GrblStreamSession::hold() {
  std::lock_guard lock(mutex_);
  return streamer_.hold(clock_.now());
}

Result<void> GrblStreamSession::resume() {
  std::lock_guard lock(mutex_);
  return streamer_.resume(clock_.now());
}

Result<void> GrblStreamSession::abort() {
  std::lock_guard lock(mutex_);
  return streamer_.abort(clock_.now());
}

Result<void> GrblStreamSession::send_command(std::string_view line) {
  std::lock_guard lock(mutex_);
  return streamer_.send_command(line, clock_.now());
}

Result<void> GrblStreamSession::send_realtime(char byte) {
  std::lock_guard lock(mutex_);
  return streamer_.send_realtime(byte);
}

StreamProgress GrblStreamSession::progress() const {
  std::lock_guard lock(mutex_);
  return streamer_.progress(clock_.now());
}

StreamProgress GrblStreamSession::wait(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  finished_cv_.wait_for(lock, timeout, [&] { return is_terminal(streamer_.state()); });
  return streamer_.progress(clock_.now());
}

std::vector<std::string> GrblStreamSession::take_messages() {
  std::lock_guard lock(mutex_);
  return std::exchange(messages_, {});
}

std::optional<grbl::StatusReport> GrblStreamSession::last_status() const {
  std::lock_guard lock(mutex_);
  return streamer_.last_status();
}

std::vector<grbl::ManualReply> GrblStreamSession::take_manual_replies() {
  std::lock_guard lock(mutex_);
  return streamer_.take_manual_replies();
}

}  // namespace basso::protocol
