#pragma once
// MachineLink over the protocol library's GRBL streamer and stream session. Private.

#include <functional>
#include <memory>
#include <mutex>
#include <optional>

#include "basso/protocol/byte_stream.h"
#include "basso/protocol/grbl_reply.h"
#include "basso/protocol/grbl_streamer.h"
#include "basso/server/machine_link.h"

namespace basso::server {

class GrblLink : public MachineLink {
 public:
  using Opener = std::function<Result<std::unique_ptr<protocol::ByteStream>>()>;
  // `opener` connects for each job (a serial port, a TCP socket, the simulator's end of a pipe).
  GrblLink(std::string name, Opener opener, protocol::grbl::StreamerOptions options);
  // A GrblStreamSession on a fresh connection; status() follows its reports.
  Result<std::unique_ptr<protocol::StreamJob>> open_stream(
      const std::string& program_text) override;
  MachineStatus status() const override;

 private:
  // Folds one status report into status_ (keeps the last WCO and overrides across reports).
  void note_status(const protocol::grbl::StatusReport& report);
  Error note_failure(const Error& e);

  std::string name_;
  Opener opener_;
  protocol::grbl::StreamerOptions options_;
  mutable std::mutex mutex_;
  MachineStatus status_;
  std::optional<std::array<double, 3>> last_wco_mm_;  // GRBL WCO, sent every 10-30 reports
};

LinkProgress to_link_progress(const protocol::StreamProgress& p);
// How a final streamer state ends the job (done, aborted, interrupted; anything else failed).
StreamEnd stream_end_of(protocol::StreamState state);
// "idle" after a job that ended done or aborted, else "error".
void note_stream_end(MachineStatus& status, const protocol::StreamProgress& p);

// transport "sim": the in-process simulated GRBL controller at the machine's sim_speedup.
Result<std::unique_ptr<MachineLink>> make_sim_link(const MachineConfig& machine);

}  // namespace basso::server
