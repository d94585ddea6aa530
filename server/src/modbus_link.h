#pragma once
// MachineLink over the protocol library's Modbus master (basso/protocol/modbus_master.h): the
// basso line-streaming register protocol (docs/modbus.md) over Modbus TCP or RTU. Private.
//
// Each job is a protocol ModbusStreamSession (a StreamJob, driven by MachineLink::stream like a
// GRBL job). Operator requests map to the protocol's commands: pause → hold (1), resume →
// resume (2) after a hold and clear_error (4) after a rejected line (the job continues with the
// next line), cancel → hold then reset (3), like cncjs's force stop. A rejected line puts the
// job in paused_error as the GRBL streamer does; nothing resumes alone. The session connects for
// each job and closes when it ends; status() keeps the last status block (state, machine
// position, feed), read every ~200 ms while streaming.

#include <chrono>
#include <memory>
#include <mutex>

#include "basso/protocol/modbus_master.h"
#include "basso/server/machine_link.h"

namespace basso::server {

class ModbusMachineLink final : public MachineLink {
 public:
  ModbusMachineLink(std::string name, protocol::modbus::ModbusMasterOptions options);
  Result<std::unique_ptr<protocol::StreamJob>> open_stream(
      const std::string& program_text) override;
  MachineStatus status() const override;

 private:
  void note_status(const protocol::modbus::ModbusStatus& status);

  std::string name_;
  protocol::modbus::ModbusMasterOptions options_;
  mutable std::mutex mutex_;
  MachineStatus status_;
};

// How often the link reads the status block for GET /api/machines while streaming.
inline constexpr std::chrono::milliseconds kModbusStatusPeriod{200};

// transport modbus-tcp (host, port, unit_id) or modbus-rtu (device, baud, unit_id; 8N1).
Result<std::unique_ptr<MachineLink>> make_modbus_link(const MachineConfig& machine);

}  // namespace basso::server
