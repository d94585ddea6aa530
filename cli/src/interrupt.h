#pragma once
// The operator's signals while a `basso` command runs: SIGINT (Ctrl-C) and SIGTERM ask it to stop
// (a stream aborts, a simulator shuts down); with hold_and_resume also SIGUSR1 = feed hold and
// SIGUSR2 = resume. Shared by `basso stream` (GRBL and Modbus) and `basso sim grbl|modbus`.

#include <chrono>

namespace basso::cli {

// Installs the handlers on construction and restores the previous ones on destruction. The flags
// are process-wide: one instance at a time. Each take_*() answers whether that signal came since
// the last take, and clears it.
class OperatorSignals {
 public:
  explicit OperatorSignals(bool hold_and_resume = true);
  ~OperatorSignals();
  OperatorSignals(const OperatorSignals&) = delete;
  OperatorSignals& operator=(const OperatorSignals&) = delete;

  bool take_stop();
  bool take_hold();
  bool take_resume();

  // Returns once SIGINT or SIGTERM came, checking every `poll` (the simulators' main loop).
  void wait_for_stop(std::chrono::milliseconds poll = std::chrono::milliseconds(50));

 private:
  bool hold_and_resume_;
};

}  // namespace basso::cli
