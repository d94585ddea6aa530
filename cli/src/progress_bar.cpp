#include "progress_bar.h"

#include <unistd.h>

#include <cstdio>

#include "basso/cli/api_client.h"

namespace basso::cli {

bool progress_bar_wanted(const ParsedArgs& a) {
  return !a.flags.count("quiet") && ::isatty(STDERR_FILENO) == 1;
}

std::string stream_progress_line(const protocol::StreamProgress& p) {
  std::string state(to_string(p.state));
  if (!p.machine_state.empty()) state += " " + p.machine_state;
  return cli::progress_bar(p.percent, static_cast<long long>(p.lines_acked),
                           static_cast<long long>(p.lines_total),
                           p.remaining_seconds.value_or(-1.0), state);
}

ProgressBar::ProgressBar(bool on, std::chrono::milliseconds min_interval)
    : on_(on), min_interval_(min_interval) {}

void ProgressBar::draw(const std::string& line) {
  if (!on_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_draw_ < min_interval_) return;
  drawn_ = true;
  last_draw_ = now;
  std::fprintf(stderr, "\r%s   ", line.c_str());
  std::fflush(stderr);
}

void ProgressBar::note(const std::string& text) const {
  std::fprintf(stderr, "%s%s\n", on_ ? "\n" : "", text.c_str());
}

void ProgressBar::finish() const {
  if (on_) std::fprintf(stderr, "\n");
}

}  // namespace basso::cli
