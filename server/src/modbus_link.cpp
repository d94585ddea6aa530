// transport modbus-tcp / modbus-rtu: a MachineLink handing out the protocol library's
// ModbusStreamSession (ModbusMaster + ModbusStreamer over libmodbus), one job at a time.
#include "modbus_link.h"

#include <algorithm>
#include <array>

#include "basso/protocol/modbus_stream_session.h"
#include "basso/protocol/stream_program.h"
#include "grbl_link.h"
#include "observed_job.h"

namespace basso::server {

namespace mb = protocol::modbus;

ModbusMachineLink::ModbusMachineLink(std::string name, mb::ModbusMasterOptions options)
    : name_(std::move(name)), options_(std::move(options)) {}

MachineStatus ModbusMachineLink::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

void ModbusMachineLink::note_status(const mb::ModbusStatus& s) {
  const std::array<double, 3> position_mm{s.position_um[0] / 1000.0, s.position_um[1] / 1000.0,
                                          s.position_um[2] / 1000.0};
  std::lock_guard lock(mutex_);
  status_.controller_state = std::string(mb::to_string(s.state));
  status_.machine_position_mm = position_mm;
  status_.x_mm = position_mm[0];
  status_.y_mm = position_mm[1];
  status_.z_mm = position_mm[2];
  status_.feed_mm_per_min = s.feed_mm_per_min;
}

Result<std::unique_ptr<protocol::StreamJob>> ModbusMachineLink::open_stream(
    const std::string& program_text) {
  auto program =
      protocol::prepare_program(program_text, name_ + " program", mb::kSlotPayloadChars + 1);
  if (!program) {
    std::lock_guard lock(mutex_);
    status_.link = "error";
    status_.last_error = program.error().to_string();
    return std::unexpected(program.error());
  }
  {
    std::lock_guard lock(mutex_);
    status_.link = "streaming";
    status_.last_error.clear();
  }
  auto session =
      std::make_unique<mb::ModbusStreamSession>(options_, std::move(*program), kModbusStatusPeriod);
  const mb::ModbusStreamSession* reports = session.get();  // lives as long as the job
  return std::make_unique<ObservedJob>(std::move(session),
                                       [this, reports](const protocol::StreamProgress& p) {
                                         if (auto s = reports->last_status())
                                           note_status(*s);  // the last one is kept after
                                         if (!protocol::is_terminal(p.state)) return;
                                         std::lock_guard lock(mutex_);
                                         note_stream_end(status_, p);
                                       });
}

Result<std::unique_ptr<MachineLink>> make_modbus_link(const MachineConfig& m) {
  mb::ModbusMasterOptions options;
  if (m.transport.kind == TransportKind::modbus_tcp) {
    options.endpoint.transport = mb::ModbusEndpoint::Transport::tcp;
    options.endpoint.host = m.transport.host;
    options.endpoint.port = m.transport.port;
    options.endpoint.unit_id = m.transport.unit_id;
  } else if (m.transport.kind == TransportKind::modbus_rtu) {
    options.endpoint =
        mb::modbus_rtu_endpoint(m.transport.device, m.transport.baud, m.transport.unit_id);
    // A full FC23 frame (~260 bytes, 10 bits each) must fit twice in the response timeout.
    const auto frame_ms = 2 * 260 * 10 * 1000 / std::max(m.transport.baud, 1);
    options.response_timeout = std::chrono::milliseconds(std::max(100, frame_ms));
  } else {
    return fail(ErrorCode::internal, "machine '" + m.name + "' is not a Modbus machine");
  }
  return std::make_unique<ModbusMachineLink>(m.name, std::move(options));
}

}  // namespace basso::server
