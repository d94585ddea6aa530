#pragma once
// A bassod child process for the end-to-end tests: its own config and data directory, an
// ephemeral port read from --port-file, output captured to a log file.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace basso::e2e {

// The daemon the recovery, crash-loop and full-disk tests start: machines/slow.json (a simulated
// GRBL at 40x real time, no baud delay) and bassod.json (loopback, data/ under `dir`, one worker)
// written into `dir` (a TempDir); the config's path.
template <class Dir>
std::filesystem::path write_slow_machine_config(Dir& dir) {
  dir.write("machines/slow.json",
            R"({"name": "slow", "transport": {"kind": "sim", "baud": 0, "sim_speedup": 40}})");
  return dir.write("bassod.json",
                   R"({"listen": "127.0.0.1:0", "data_dir": "data", "machines_dir": "machines",
        "profiles_dir": ")" BASSO_SOURCE_DIR
                   R"(/config/machines", "tools_file": ")" BASSO_SOURCE_DIR
                   R"(/config/tools.json", "workers": 1})");
}

// A 10 mm square traced `moves` segments long at 1200 mm/min: a job that streams for a while.
inline std::string square_moves_program(int moves) {
  std::string p = "G21 G90\nM3 S12000\nG0 Z5\nG0 X0 Y0\nG1 Z-1 F600\n";
  const char* corners[] = {"X10 Y0", "X10 Y10", "X0 Y10", "X0 Y0"};
  for (int i = 0; i < moves; ++i) p += std::string("G1 ") + corners[i % 4] + " F1200\n";
  return p + "G0 Z5\nM5\n";
}

class DaemonProcess {
 public:
  DaemonProcess(std::filesystem::path config, std::filesystem::path dir)
      : config_(std::move(config)), dir_(std::move(dir)) {}
  ~DaemonProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  // Starts bassod; returns the port, or -1 when it exited or did not listen within 20 s.
  int start(std::vector<std::string> extra = {}) {
    const auto port_file = dir_ / "port";
    std::filesystem::remove(port_file);
    std::vector<std::string> args = {BASSO_BINARY_DIR "/server/bassod", "--config",
                                     config_.string(), "--port-file", port_file.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      const std::string log = (dir_ / "bassod.log").string();
      FILE* f = std::freopen(log.c_str(), "a", stdout);
      (void)f;
      ::dup2(::fileno(stdout), 2);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      std::ifstream in(port_file);
      int port = 0;
      if (in >> port && port > 0) return port;
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        pid_ = -1;
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }
  void signal(int sig) const { ::kill(pid_, sig); }
  // Waits for the process to end; its exit status (128 + signal when killed).
  int wait() {
    if (pid_ <= 0) return exit_status_;
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return exit_status_;
  }
  std::string log() const {
    std::ifstream in(dir_ / "bassod.log");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  std::filesystem::path config_, dir_;
  pid_t pid_ = -1;
  int exit_status_ = -1;
};

}  // namespace basso::e2e
