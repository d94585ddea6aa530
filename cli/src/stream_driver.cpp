#include "stream_driver.h"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cstdio>

#include "interrupt.h"

namespace basso::cli {
namespace {

using namespace std::chrono_literals;
namespace pr = protocol;

// Raw keys from a terminal on stdin while it lives; restores the terminal after.
class KeyReader {
 public:
  KeyReader() : active_(::isatty(STDIN_FILENO) == 1) {
    if (!active_ || ::tcgetattr(STDIN_FILENO, &saved_) != 0) {
      active_ = false;
      return;
    }
    termios raw = saved_;
    raw.c_lflag &= ~(ICANON | ECHO);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    ::tcsetattr(STDIN_FILENO, TCSANOW, &raw);
  }
  ~KeyReader() {
    if (active_) ::tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  KeyReader(const KeyReader&) = delete;
  KeyReader& operator=(const KeyReader&) = delete;
  // Whether standard input is a terminal the operator can type on.
  bool active() const { return active_; }
  int key() {
    if (!active_) return -1;
    pollfd p{STDIN_FILENO, POLLIN, 0};
    char c = 0;
    if (::poll(&p, 1, 0) == 1 && ::read(STDIN_FILENO, &c, 1) == 1) return c;
    return -1;
  }

 private:
  bool active_;
  termios saved_{};
};

void handle_operator(pr::StreamJob& job, KeyReader& keys, OperatorSignals& signals,
                     pr::StreamState state) {
  const int key = keys.key();
  auto report = [](const Result<void>& r) {
    if (!r) std::fprintf(stderr, "\n%s\n", r.error().message.c_str());
  };
  if (signals.take_stop() || key == 'a' || key == 'q') {
    if (state != pr::StreamState::aborting) report(job.abort());
  } else if (signals.take_hold() || key == 'h' || key == ' ') {
    report(job.hold());
  } else if (signals.take_resume() || key == 'r' || key == 'c') {
    report(job.resume());
  } else if (key == '+' || key == '-' || key == '=') {  // feed override +10 %, -10 %, 100 %
    report(job.send_realtime(key == '+' ? '\x91' : key == '-' ? '\x92' : '\x90'));
  }
}

// Applies the policy when the job has just entered paused_error.
void on_controller_error(pr::StreamJob& job, ProgressBar& bar, OnError policy, bool terminal,
                         DriveResult& out) {
  if (!out.progress.fault) return;  // the caller checks it; a paused_error always has one
  const pr::StreamFault& fault = *out.progress.fault;
  const bool wait = policy == OnError::pause || (policy == OnError::automatic && terminal);
  if (policy == OnError::skip) {
    bar.note(fault.error.to_string() + "\ncontinuing with the next line (--on-error continue)");
    if (auto r = job.resume(); !r) bar.note(r.error().message);
  } else if (wait) {
    bar.note(fault.error.to_string() + "\npaused (feed hold): " +
             (terminal ? "r or SIGUSR2" : "SIGUSR2") + " = continue with the next line, " +
             (terminal ? "a or Ctrl-C" : "SIGINT/SIGTERM") + " = abort");
  } else if (!out.aborted_on) {
    // Nobody can answer (or --on-error abort): stop the machine rather than hold with the
    // spindle on.
    out.aborted_on = fault;
    bar.note(fault.error.to_string() + "\n" +
             (terminal ? "--on-error abort" : "no operator at a terminal") +
             ": aborting (feed hold, then the controller's reset; --on-error pause waits)");
    if (auto r = job.abort(); !r) bar.note(r.error().message);
  }
}

}  // namespace

Result<OnError> parse_on_error(const std::optional<std::string>& value, bool allow_continue) {
  if (!value) return OnError::automatic;
  if (*value == "pause") return OnError::pause;
  if (*value == "abort") return OnError::abort;
  if (*value == "continue" && allow_continue) return OnError::skip;
  return fail(ErrorCode::invalid_argument,
              std::string("--on-error must be pause") +
                  (allow_continue ? ", abort or continue" : " or abort") + ", not '" + *value +
                  "'");
}

DriveResult drive_stream(pr::StreamJob& job, ProgressBar& bar, OnError on_error) {
  OperatorSignals signals;
  KeyReader keys;
  DriveResult out;
  out.progress = job.progress();
  // Not the job's state: a job already paused on a rejected line when the driver starts (the
  // controller can reject a line before the first look) gets the policy too.
  pr::StreamState shown = pr::StreamState::connecting;
  while (!is_terminal(out.progress.state)) {
    out.progress = job.wait(100ms);
    for (const auto& m : job.take_messages()) bar.note(m);
    if (out.progress.state == pr::StreamState::paused_error && shown != out.progress.state &&
        out.progress.fault) {
      ++out.paused_on_errors;
      on_controller_error(job, bar, on_error, keys.active(), out);
    }
    shown = out.progress.state;
    bar.draw(out.progress);
    handle_operator(job, keys, signals, out.progress.state);
  }
  bar.finish();
  return out;
}

pr::StreamProgress reported_progress(const DriveResult& result) {
  pr::StreamProgress p = result.progress;
  if (result.aborted_on && p.state == pr::StreamState::aborted) p.fault = result.aborted_on;
  if (p.state == pr::StreamState::done) p.fault.reset();
  return p;
}

int stream_exit_status(const DriveResult& result, bool check_mode) {
  const pr::StreamProgress& p = result.progress;
  if (result.aborted_on && p.state == pr::StreamState::aborted) {
    std::printf(
        "stopped at line %zu on the controller error (no terminal, or --on-error abort): feed "
        "hold, "
        "then the controller's reset (GRBL's stops the spindle)\n",
        result.aborted_on->program_line);
    return exit_status(result.aborted_on->error.code);
  }
  if (p.state == pr::StreamState::done && check_mode && !p.controller_errors.empty()) {
    // Check mode ends done with every error collected: the program has lines GRBL rejects.
    std::printf("check mode: %zu line(s) rejected by the controller\n", p.controller_errors.size());
    return exit_status(ErrorCode::parse_error);
  }
  if (p.state == pr::StreamState::done) {
    if (result.paused_on_errors > 0)
      std::printf(
          "done after the operator continued past %zu rejected line(s); those lines did not run\n",
          result.paused_on_errors);
    return 0;
  }
  if (p.state == pr::StreamState::aborted)
    return exit_status(ErrorCode::cancelled);  // the operator's abort
  return exit_status(p.fault ? p.fault->error.code : ErrorCode::internal);
}

}  // namespace basso::cli
