#pragma once
// Child processes of the built `basso` program for the end-to-end tests: run one to its end and
// capture stdout + stderr, or keep one running in the background (a simulator) whose first
// stdout line is read with a bounded wait and which is stopped — SIGTERM, then SIGKILL — when
// the guard goes out of scope, so no test leaves a process behind.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace basso::e2e {

inline const std::string kBassoProgram = BASSO_BINARY_DIR "/cli/basso";

struct CliResult {
  int exit_status = -1;  // the exit code; 128 + signal number when killed
  std::string output;    // stdout and stderr together
};

namespace detail {

// Forks and execs basso with `args`; the child's stdout and stderr (both, or only stdout when
// `merge_stderr` is false, stderr then going to /dev/null) go to the returned pipe's read end.
inline pid_t spawn_basso(const std::vector<std::string>& args, int& read_fd, bool merge_stderr) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    if (merge_stderr) {
      ::dup2(fds[1], STDERR_FILENO);
    } else {
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, STDERR_FILENO);
    }
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(in, STDIN_FILENO);
    std::vector<std::string> all = {kBassoProgram};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  if (pid < 0) {
    ::close(fds[0]);
    return -1;
  }
  read_fd = fds[0];
  return pid;
}

inline int decode_status(int status) {
  return WIFEXITED(status)     ? WEXITSTATUS(status)
         : WIFSIGNALED(status) ? 128 + WTERMSIG(status)
                               : -1;
}

}  // namespace detail

// Runs `basso ARGS...` (no shell) to its end; kills it after `limit` (exit status then 137).
inline CliResult run_basso(const std::vector<std::string>& args,
                           std::chrono::milliseconds limit = std::chrono::seconds(60)) {
  CliResult r;
  int fd = -1;
  const pid_t pid = detail::spawn_basso(args, fd, true);
  if (pid < 0) return r;
  const auto deadline = std::chrono::steady_clock::now() + limit;
  char buffer[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      ::kill(pid, SIGKILL);
      break;
    }
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n <= 0) break;
    r.output.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.exit_status = detail::decode_status(status);
  return r;
}

// `basso` with `words` split at spaces — no shell, so no quoting: for arguments without spaces
// (the tests' paths have none).
inline CliResult run_basso_line(const std::string& words,
                                std::chrono::milliseconds limit = std::chrono::seconds(60)) {
  std::vector<std::string> args;
  for (std::size_t at = 0; at < words.size();) {
    const std::size_t end = std::min(words.find(' ', at), words.size());
    if (end > at) args.push_back(words.substr(at, end - at));
    at = end + 1;
  }
  return run_basso(args, limit);
}

// A background `basso` (e.g. `sim grbl --tcp 127.0.0.1:0`); stopped when destroyed.
class BackgroundBasso {
 public:
  // `merge_stderr`: read stderr with stdout (a `basso stream` whose notes go to stderr).
  explicit BackgroundBasso(const std::vector<std::string>& args, bool merge_stderr = false) {
    pid_ = detail::spawn_basso(args, fd_, merge_stderr);
  }
  ~BackgroundBasso() { stop(); }
  BackgroundBasso(const BackgroundBasso&) = delete;
  BackgroundBasso& operator=(const BackgroundBasso&) = delete;

  // The next stdout line (without '\n'), or nothing when none came within `limit`.
  std::optional<std::string> read_line(std::chrono::milliseconds limit = std::chrono::seconds(15)) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (pending_.find('\n') == std::string::npos) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (fd_ < 0 || left.count() <= 0) return std::nullopt;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char buffer[1024];
      const ssize_t n = ::read(fd_, buffer, sizeof buffer);
      if (n <= 0) return std::nullopt;
      pending_.append(buffer, static_cast<std::size_t>(n));
    }
    const auto eol = pending_.find('\n');
    std::string line = pending_.substr(0, eol);
    pending_.erase(0, eol + 1);
    return line;
  }

  // SIGTERM, up to `grace` for it to end, then SIGKILL; the exit status (128 + signal if killed).
  int stop(std::chrono::milliseconds grace = std::chrono::seconds(5)) {
    if (pid_ <= 0) return exit_status_;
    ::kill(pid_, SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + grace;
    int status = 0;
    pid_t done = 0;
    while ((done = ::waitpid(pid_, &status, WNOHANG)) == 0 &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (done == 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
    }
    exit_status_ = detail::decode_status(status);
    pid_ = -1;
    // The rest of stdout (the simulator's closing statistics), for the caller to inspect.
    char buffer[1024];
    for (ssize_t n; fd_ >= 0 && (n = ::read(fd_, buffer, sizeof buffer)) > 0;)
      pending_.append(buffer, static_cast<std::size_t>(n));
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    return exit_status_;
  }
  const std::string& rest() const { return pending_; }
  // Sends `signal` to the process (SIGUSR1/SIGUSR2 for `basso stream`).
  void signal(int signal) const {
    if (pid_ > 0) ::kill(pid_, signal);
  }
  // Waits up to `limit` for the process to end by itself (then stop() ends it): its exit status,
  // with everything it printed since the last read_line() in rest().
  int wait(std::chrono::milliseconds limit) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    int status = 0;
    while (pid_ > 0 && std::chrono::steady_clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (fd_ >= 0 && ::poll(&p, 1, 10) > 0) {
        char buffer[1024];
        const ssize_t n = ::read(fd_, buffer, sizeof buffer);
        if (n > 0) pending_.append(buffer, static_cast<std::size_t>(n));
      }
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_status_ = detail::decode_status(status);
        pid_ = -1;
      }
    }
    if (pid_ > 0) return stop();
    char buffer[1024];
    for (ssize_t n; fd_ >= 0 && (n = ::read(fd_, buffer, sizeof buffer)) > 0;)
      pending_.append(buffer, static_cast<std::size_t>(n));
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    return exit_status_;
  }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  int exit_status_ = -1;
  std::string pending_;
};

// The run failed with `status` and said `words`, without an "internal" error.
inline void expect_cli_failure(const CliResult& run, int status, const std::string& words) {
  EXPECT_EQ(run.exit_status, status) << run.output;
  EXPECT_NE(run.output.find(words), std::string::npos)
      << "wanted '" << words << "' in: " << run.output;
  EXPECT_EQ(run.output.find("internal"), std::string::npos) << run.output;
}

}  // namespace basso::e2e
