#include "basso/protocol/modbus_stream_session.h"

#include <utility>

namespace basso::protocol::modbus {

ModbusStreamSession::ModbusStreamSession(ModbusMasterOptions options, StreamProgram program,
                                         std::chrono::milliseconds status_period)
    : description_(options.endpoint.describe()), master_([&] {
        options.return_on_error = false;  // a rejected line waits for the operator
        return std::move(options);
      }()) {
  progress_.lines_total = program.lines.size();
  thread_ = std::thread([this, p = std::move(program), status_period]() mutable {
    run(std::move(p), status_period);
  });
}

ModbusStreamSession::~ModbusStreamSession() {
  {
    std::lock_guard lock(mutex_);
    if (!is_terminal(progress_.state)) {
      master_.hold();
      master_.abort();
    }
  }
  thread_.join();
}

void ModbusStreamSession::run(StreamProgram program, std::chrono::milliseconds status_period) {
  auto last_read = std::chrono::steady_clock::now() - status_period;
  auto report = master_.stream(std::move(program), [&](const StreamProgress& p) {
    std::optional<ModbusStatus> status;
    if (const auto now = std::chrono::steady_clock::now(); now - last_read >= status_period) {
      last_read = now;
      if (auto s = master_.read_status()) status = *s;  // between transactions, this thread
    }
    std::lock_guard lock(mutex_);
    // A terminal state is published only with the report, below: whoever sees `done` may
    // read report() at once.
    if (!is_terminal(p.state)) progress_ = p;
    if (status) last_status_ = status;
    changed_.notify_all();
  });
  // The last known position, kept after (not over a link that just gave up).
  const bool link_lost = !report || report->progress.state == StreamState::interrupted;
  auto final_status = link_lost ? Result<ModbusStatus>(fail(ErrorCode::connection_lost, ""))
                                : master_.read_status();
  std::lock_guard lock(mutex_);
  if (report) {
    progress_ = report->progress;
    report_ = *report;
  } else {  // a bad argument (a line too long for a slot): nothing was sent
    progress_.state = StreamState::failed;
    progress_.fault =
        StreamFault{report.error(), static_cast<std::size_t>(report.error().line), {}, 0};
  }
  if (final_status)
    last_status_ = *final_status;
  else if (report)
    last_status_ = report->final_status;
  finished_ = true;
  changed_.notify_all();
}

Result<void> ModbusStreamSession::refuse_if_final(std::string_view what) const {
  if (!is_terminal(progress_.state)) return {};
  return fail(ErrorCode::conflict, std::string(what) + ": the job is already " +
                                       std::string(to_string(progress_.state)));
}

Result<void> ModbusStreamSession::hold() {
  std::lock_guard lock(mutex_);
  if (auto r = refuse_if_final("hold"); !r) return r;
  master_.hold();
  held_ = true;
  return {};
}

Result<void> ModbusStreamSession::resume() {
  std::lock_guard lock(mutex_);
  if (auto r = refuse_if_final("resume"); !r) return r;
  if (progress_.state != StreamState::paused_error && !held_)
    return fail(ErrorCode::conflict, "resume: the job is " +
                                         std::string(to_string(progress_.state)) +
                                         ", not held or paused on an error");
  if (progress_.state == StreamState::paused_error) master_.continue_after_error();
  if (held_) master_.resume();
  held_ = false;
  return {};
}

Result<void> ModbusStreamSession::abort() {
  std::lock_guard lock(mutex_);
  if (auto r = refuse_if_final("abort"); !r) return r;
  master_.hold();  // force stop: feed hold, then the reset drops the queued lines
  master_.abort();
  return {};
}

Result<void> ModbusStreamSession::send_command(std::string_view) {
  return fail(ErrorCode::unsupported, "the basso Modbus protocol has no manual command channel");
}

Result<void> ModbusStreamSession::send_realtime(char) {
  return fail(ErrorCode::unsupported, "the basso Modbus protocol has no feed overrides");
}

StreamProgress ModbusStreamSession::progress() const {
  std::lock_guard lock(mutex_);
  return progress_;
}

StreamProgress ModbusStreamSession::wait(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return finished_; });
  return progress_;
}

std::vector<std::string> ModbusStreamSession::take_messages() { return {}; }

std::optional<ModbusStreamReport> ModbusStreamSession::report() const {
  std::lock_guard lock(mutex_);
  return report_;
}

std::optional<ModbusStatus> ModbusStreamSession::last_status() const {
  std::lock_guard lock(mutex_);
  return last_status_;
}

}  // namespace basso::protocol::modbus
