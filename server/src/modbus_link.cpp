// transport modbus-tcp / modbus-rtu: a MachineLink driving the protocol library's ModbusMaster
// (which runs the ModbusStreamer state machine over libmodbus) for one job at a time.
#include "modbus_link.h"

#include <algorithm>

#include "basso/protocol/stream_program.h"
#include "grbl_link.h"

namespace basso::server {
namespace {

namespace mb = protocol::modbus;
using SteadyClock = std::chrono::steady_clock;
// Progress callbacks to the job runner: on every state change, else at most this often (the
// master calls back after every transaction, ~1 ms apart on loopback).
constexpr std::chrono::milliseconds kProgressPeriod{20};

}  // namespace

ModbusMachineLink::ModbusMachineLink(std::string name, mb::ModbusMasterOptions options)
    : name_(std::move(name)), options_(std::move(options)) {
  options_.return_on_error = false;  // a rejected line waits for the operator (job paused)
}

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

StreamOutcome ModbusMachineLink::failed(const Error& e) {
  std::lock_guard lock(mutex_);
  status_.link = "error";
  status_.last_error = e.to_string();
  StreamOutcome out;
  out.end = StreamEnd::failed;
  out.error = e;
  return out;
}

StreamOutcome ModbusMachineLink::stream(const std::string& program_text, StreamCommands& commands,
                                        const std::function<void(const LinkProgress&)>& on_progress) {
  auto program = protocol::prepare_program(program_text, name_ + " program", mb::kSlotPayloadChars + 1);
  if (!program) return failed(program.error());
  {
    std::lock_guard lock(mutex_);
    status_.link = "streaming";
    status_.last_error.clear();
  }
  mb::ModbusMaster master(options_);
  bool held = false;
  auto state = protocol::StreamState::connecting;
  auto last_progress = SteadyClock::now() - std::chrono::seconds(1), last_status = last_progress;
  auto report = master.stream(std::move(*program), [&](const protocol::StreamProgress& p) {
    for (auto c : commands.take()) {
      if (c == StreamCommands::Kind::hold) {
        master.hold();
        held = true;
      } else if (c == StreamCommands::Kind::resume) {
        if (p.state == protocol::StreamState::paused_error) master.continue_after_error();
        if (held) master.resume();
        held = false;
      } else if (c == StreamCommands::Kind::abort) {
        master.hold();  // force stop: feed hold, then the soft reset drops the queued lines
        master.abort();
      }
    }
    const auto now = SteadyClock::now();
    if (now - last_status >= kModbusStatusPeriod) {
      last_status = now;
      if (auto s = master.read_status()) note_status(*s);  // between transactions, same thread
    }
    if (p.state != state || now - last_progress >= kProgressPeriod) {
      state = p.state;
      last_progress = now;
      on_progress(to_link_progress(p));
    }
  });
  if (!report) return failed(report.error());
  if (auto s = master.read_status()) note_status(*s);  // the last known position, kept after
  else note_status(report->final_status);
  on_progress(to_link_progress(report->progress));
  StreamOutcome out;
  out.progress = to_link_progress(report->progress);
  out.end = stream_end_of(report->progress.state);
  // The Modbus streamer keeps the fault of a line the operator continued past; a job that then
  // ran to the end is not in error (the GRBL streamer clears it on resume).
  if (report->progress.fault && out.end != StreamEnd::done) out.error = report->progress.fault->error;
  if (out.end == StreamEnd::done) out.progress.fault.reset();
  std::lock_guard lock(mutex_);
  status_.link = out.end == StreamEnd::done || out.end == StreamEnd::aborted ? "idle" : "error";
  if (out.error) status_.last_error = out.error->to_string();
  return out;
}

Result<std::unique_ptr<MachineLink>> make_modbus_link(const MachineConfig& m) {
  mb::ModbusMasterOptions options;
  if (m.transport.kind == TransportKind::modbus_tcp) {
    options.endpoint.transport = mb::ModbusEndpoint::Transport::tcp;
    options.endpoint.host = m.transport.host;
    options.endpoint.port = m.transport.port;
    options.endpoint.unit_id = m.transport.unit_id;
  } else if (m.transport.kind == TransportKind::modbus_rtu) {
    options.endpoint = mb::modbus_rtu_endpoint(m.transport.device, m.transport.baud, m.transport.unit_id);
    // A full FC23 frame (~260 bytes, 10 bits each) must fit twice in the response timeout.
    const auto frame_ms = 2 * 260 * 10 * 1000 / std::max(m.transport.baud, 1);
    options.response_timeout = std::chrono::milliseconds(std::max(100, frame_ms));
  } else {
    return fail(ErrorCode::internal, "machine '" + m.name + "' is not a Modbus machine");
  }
  return std::make_unique<ModbusMachineLink>(m.name, std::move(options));
}

}  // namespace basso::server
