#pragma once
// A Modbus stream as a StreamJob (stream_job.h): the ModbusMaster (modbus_master.h) runs its
// stream on the session's own thread, operator calls from any thread are queued to it, and
// progress snapshots are kept for progress()/wait(). With it `basso stream` and the daemon drive
// GRBL and Modbus jobs through one loop.
//
// Operator mapping (docs/modbus.md): hold → command hold; resume → clear_error after a rejected
// line (continue with the next line) and command resume after a hold; abort → hold, then reset.
// A rejected line waits in paused_error for resume() or abort(): the session never continues or
// stops on its own (ModbusMasterOptions::return_on_error is not used).

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "basso/protocol/modbus_master.h"
#include "basso/protocol/stream_job.h"

namespace basso::protocol::modbus {

class ModbusStreamSession final : public StreamJob {
 public:
  // Starts streaming at once (connecting first). `status_period`: how often the status block is
  // read for last_status() while streaming (the stream's own reads do not decode positions).
  ModbusStreamSession(ModbusMasterOptions options, StreamProgram program,
                      std::chrono::milliseconds status_period = std::chrono::milliseconds(200));
  // Aborts a job still running (hold + reset), then joins the stream thread.
  ~ModbusStreamSession() override;
  ModbusStreamSession(const ModbusStreamSession&) = delete;
  ModbusStreamSession& operator=(const ModbusStreamSession&) = delete;

  Result<void> hold() override;
  Result<void> resume() override;
  Result<void> abort() override;
  Result<void> send_command(std::string_view line) override;  // unsupported: no MDI channel
  Result<void> send_realtime(char byte) override;             // unsupported: no overrides
  StreamProgress progress() const override;
  StreamProgress wait(std::chrono::milliseconds timeout) override;
  std::vector<std::string> take_messages() override;
  std::string link_description() const override { return description_; }

  // The master's report (link statistics, lines executed) once the job is final; nullopt before.
  std::optional<ModbusStreamReport> report() const;
  // The controller's status block as last read, nullopt before the first read.
  std::optional<ModbusStatus> last_status() const;

 private:
  void run(StreamProgram program, std::chrono::milliseconds status_period);
  Result<void> refuse_if_final(std::string_view what) const;  // caller holds mutex_

  std::string description_;
  ModbusMaster master_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  StreamProgress progress_;
  std::optional<ModbusStreamReport> report_;
  std::optional<ModbusStatus> last_status_;
  bool finished_ = false;  // the stream thread is done: progress_ is final
  bool held_ = false;      // an operator hold is in force (resume() sends the resume command)
  std::thread thread_;
};

}  // namespace basso::protocol::modbus
