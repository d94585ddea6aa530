#pragma once
// The one-line progress bar of the long-running `basso` commands (stream over GRBL or Modbus,
// submit --follow): redrawn in place on stderr, only on a terminal and without --quiet. The line's
// text is cli::progress_bar (basso/cli/api_client.h), so every command shows the same bar:
// "[#########.....................]  30.0%  120/400 lines  ETA 1:05  streaming Run".

#include <chrono>
#include <string>

#include "args.h"
#include "basso/protocol/stream_progress.h"

namespace basso::cli {

// True when a bar should be drawn: no --quiet flag in `a` and stderr is a terminal.
bool progress_bar_wanted(const ParsedArgs& a);

// The bar's text for a stream: percent, lines acknowledged of all, time left, stream state and
// the controller's last reported state.
std::string stream_progress_line(const protocol::StreamProgress& p);

class ProgressBar {
 public:
  // `on` false: every call does nothing. Redraws at most once per `min_interval` (0 = every draw).
  explicit ProgressBar(bool on,
                       std::chrono::milliseconds min_interval = std::chrono::milliseconds(100));
  bool on() const { return on_; }

  // "\r" + line on stderr, flushed; skipped when the last draw was less than min_interval ago.
  void draw(const std::string& line);
  void draw(const protocol::StreamProgress& p) {
    if (on_) draw(stream_progress_line(p));
  }
  // A message on a line of its own on stderr, not run into the bar.
  void note(const std::string& text) const;
  // Ends the bar's line (a newline) so what follows starts on its own line.
  void finish() const;

 private:
  bool on_;
  std::chrono::milliseconds min_interval_;
  std::chrono::steady_clock::time_point last_draw_{};
  bool drawn_ = false;
};

}  // namespace basso::cli
