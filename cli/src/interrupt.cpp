#include "interrupt.h"

#include <signal.h>

#include <csignal>
#include <thread>

namespace basso::cli {
namespace {

volatile std::sig_atomic_t g_stop = 0, g_hold = 0, g_resume = 0;
extern "C" void on_stop(int) { g_stop = 1; }
extern "C" void on_hold(int) { g_hold = 1; }
extern "C" void on_resume(int) { g_resume = 1; }

struct Saved {
  struct sigaction stop_int {
  }, stop_term{}, hold{}, resume{};
};
Saved g_saved;

void install(int signal_number, void (*handler)(int), struct sigaction* previous) {
  struct sigaction action {};
  action.sa_handler = handler;
  sigemptyset(&action.sa_mask);
  ::sigaction(signal_number, &action, previous);
}

bool take(volatile std::sig_atomic_t& flag) {
  if (!flag) return false;
  flag = 0;
  return true;
}

}  // namespace

OperatorSignals::OperatorSignals(bool hold_and_resume) : hold_and_resume_(hold_and_resume) {
  g_stop = 0;
  g_hold = 0;
  g_resume = 0;
  install(SIGINT, on_stop, &g_saved.stop_int);
  install(SIGTERM, on_stop, &g_saved.stop_term);
  if (hold_and_resume_) {
    install(SIGUSR1, on_hold, &g_saved.hold);
    install(SIGUSR2, on_resume, &g_saved.resume);
  }
}

OperatorSignals::~OperatorSignals() {
  ::sigaction(SIGINT, &g_saved.stop_int, nullptr);
  ::sigaction(SIGTERM, &g_saved.stop_term, nullptr);
  if (hold_and_resume_) {
    ::sigaction(SIGUSR1, &g_saved.hold, nullptr);
    ::sigaction(SIGUSR2, &g_saved.resume, nullptr);
  }
}

bool OperatorSignals::take_stop() { return take(g_stop); }
bool OperatorSignals::take_hold() { return take(g_hold); }
bool OperatorSignals::take_resume() { return take(g_resume); }

void OperatorSignals::wait_for_stop(std::chrono::milliseconds poll) {
  while (!take_stop()) std::this_thread::sleep_for(poll);
}

}  // namespace basso::cli
