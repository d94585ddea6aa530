#pragma once
// The driver that puts a streamer on a real link: it owns the ByteStream and one I/O thread that
// writes the streamer's output, reads with a short timeout, feeds bytes and time in, and ticks
// it. Operator calls (hold/resume/abort/commands) and progress snapshots are thread-safe. Used by
// `basso stream` and by the daemon (one session per running job).
//
// It implements StreamJob (stream_job.h), the face the CLI and the daemon drive.

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "basso/base/clock.h"
#include "basso/protocol/byte_stream.h"
#include "basso/protocol/grbl_streamer.h"
#include "basso/protocol/stream_job.h"
#include "basso/protocol/stream_progress.h"

namespace basso::protocol {

class GrblStreamSession final : public StreamJob {
 public:
  // Starts the I/O thread at once. `clock` must outlive the session.
  GrblStreamSession(std::unique_ptr<ByteStream> link, grbl::Streamer streamer,
                    const Clock& clock = default_clock());
  // Aborts a job still running (feed hold + soft reset, up to 3 s), then joins the I/O thread,
  // which closes the link when the job reaches a final state.
  ~GrblStreamSession() override;
  GrblStreamSession(const GrblStreamSession&) = delete;
  GrblStreamSession& operator=(const GrblStreamSession&) = delete;

  Result<void> hold() override;
  Result<void> resume() override;
  Result<void> abort() override;
  Result<void> send_command(std::string_view line) override;
  Result<void> send_realtime(char byte) override;
  StreamProgress progress() const override;
  StreamProgress wait(std::chrono::milliseconds timeout) override;
  std::vector<std::string> take_messages() override;
  std::vector<grbl::ManualReply> take_manual_replies();
  // The controller's latest `<...>` status report as parsed (grbl_reply.h), nullopt before the
  // first. GRBL sends WCO and Ov only every 10-30 reports, so a caller that wants them keeps the
  // last ones it saw. Thread-safe; observes only.
  std::optional<grbl::StatusReport> last_status() const;
  std::string link_description() const override { return description_; }

  static const Clock& default_clock();

 private:
  void run();
  bool write_pending(std::string& out);

  std::unique_ptr<ByteStream> link_;
  std::string description_;
  const Clock& clock_;
  mutable std::mutex mutex_;
  std::condition_variable finished_cv_;
  grbl::Streamer streamer_;
  std::vector<std::string> messages_;
  bool stop_requested_ = false;
  std::thread thread_;
};

}  // namespace basso::protocol
