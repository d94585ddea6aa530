#include "basso/server/machine_link.h"

#include <chrono>

#include "basso/protocol/grbl_realtime.h"
#include "basso/protocol/serial_port_stream.h"
#include "basso/protocol/stream_session.h"
#include "basso/protocol/tcp_stream.h"
#include "grbl_link.h"
#include "modbus_link.h"
#include "observed_job.h"

namespace basso::server {

using namespace std::chrono_literals;

namespace {
// The GRBL real-time byte of an override command (grbl_realtime.h).
char override_byte(StreamCommands::Kind k) {
  namespace rt = protocol::grbl::realtime;
  switch (k) {
    case StreamCommands::Kind::feed_plus_10:
      return rt::feed_override_plus_10;
    case StreamCommands::Kind::feed_minus_10:
      return rt::feed_override_minus_10;
    case StreamCommands::Kind::rapid_50:
      return rt::rapid_override_50;
    case StreamCommands::Kind::rapid_25:
      return rt::rapid_override_25;
    case StreamCommands::Kind::rapid_100:
      return rt::rapid_override_100;
    default:
      return rt::feed_override_reset;
  }
}
}  // namespace

LinkProgress to_link_progress(const protocol::StreamProgress& p) {
  LinkProgress out;
  out.lines_total = static_cast<std::int64_t>(p.lines_total);
  out.lines_sent = static_cast<std::int64_t>(p.lines_sent);
  out.lines_acked = static_cast<std::int64_t>(p.lines_acked);
  out.last_acked_source_line = static_cast<std::int64_t>(p.last_acked_source_line);
  out.bytes_sent = p.bytes_sent;
  out.percent = p.percent;
  out.remaining_seconds = p.remaining_seconds;
  out.machine_state = p.machine_state;
  out.paused_by_error = p.state == protocol::StreamState::paused_error;
  if (p.fault) out.fault = p.fault->error;
  return out;
}

StreamEnd stream_end_of(protocol::StreamState state) {
  switch (state) {
    case protocol::StreamState::done:
      return StreamEnd::done;
    case protocol::StreamState::aborted:
      return StreamEnd::aborted;
    case protocol::StreamState::interrupted:
      return StreamEnd::interrupted;
    default:
      return StreamEnd::failed;
  }
}

void note_stream_end(MachineStatus& status, const protocol::StreamProgress& p) {
  const StreamEnd end = stream_end_of(p.state);
  status.link = end == StreamEnd::done || end == StreamEnd::aborted ? "idle" : "error";
  if (p.fault && end != StreamEnd::done) status.last_error = p.fault->error.to_string();
}

StreamOutcome MachineLink::stream(const std::string& program_text, StreamCommands& commands,
                                  const std::function<void(const LinkProgress&)>& on_progress) {
  StreamOutcome out;
  auto job = open_stream(program_text);
  if (!job) {
    out.end = StreamEnd::failed;
    out.error = job.error();
    return out;
  }
  protocol::StreamProgress p;
  for (;;) {
    for (auto c : commands.take()) {
      Result<void> r = c == StreamCommands::Kind::hold     ? (*job)->hold()
                       : c == StreamCommands::Kind::resume ? (*job)->resume()
                       : c == StreamCommands::Kind::abort  ? (*job)->abort()
                                                          : (*job)->send_realtime(override_byte(c));
      (void)r;  // a hold on a finishing stream is a no-op conflict
    }
    p = (*job)->wait(50ms);
    on_progress(to_link_progress(p));
    if (protocol::is_terminal(p.state)) break;
  }
  out.progress = to_link_progress(p);
  out.end = stream_end_of(p.state);
  // A line the operator continued past is no failure of a job that then ran to its end (the
  // Modbus streamer keeps its fault; the GRBL streamer clears it on resume).
  if (p.fault && out.end != StreamEnd::done) out.error = p.fault->error;
  if (out.end == StreamEnd::done) out.progress.fault.reset();
  return out;
}

GrblLink::GrblLink(std::string name, Opener opener, protocol::grbl::StreamerOptions options)
    : name_(std::move(name)), opener_(std::move(opener)), options_(options) {}

void GrblLink::note_status(const protocol::grbl::StatusReport& r) {
  std::lock_guard lock(mutex_);
  if (r.wco) last_wco_mm_ = r.wco;
  auto shifted = [](const std::array<double, 3>& a, const std::array<double, 3>& b, double sign) {
    return std::array<double, 3>{a[0] + sign * b[0], a[1] + sign * b[1], a[2] + sign * b[2]};
  };
  if (r.mpos) {
    status_.machine_position_mm = r.mpos;
    status_.work_position_mm.reset();
    if (last_wco_mm_) status_.work_position_mm = shifted(*r.mpos, *last_wco_mm_, -1);
  } else if (r.wpos) {
    status_.work_position_mm = r.wpos;
    status_.machine_position_mm.reset();
    if (last_wco_mm_) status_.machine_position_mm = shifted(*r.wpos, *last_wco_mm_, +1);
  }
  const auto& shown =
      status_.work_position_mm ? status_.work_position_mm : status_.machine_position_mm;
  if (shown) {
    status_.x_mm = (*shown)[0];
    status_.y_mm = (*shown)[1];
    status_.z_mm = (*shown)[2];
  }
  if (r.feed_mm_per_min) status_.feed_mm_per_min = r.feed_mm_per_min;
  if (r.spindle_rpm) status_.spindle_rpm = r.spindle_rpm;
  if (r.overrides_percent) status_.overrides_percent = r.overrides_percent;
}

MachineStatus GrblLink::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

Error GrblLink::note_failure(const Error& e) {
  std::lock_guard lock(mutex_);
  status_.link = "error";
  status_.last_error = e.to_string();
  return e;
}

Result<std::unique_ptr<protocol::StreamJob>> GrblLink::open_stream(
    const std::string& program_text) {
  auto program =
      protocol::prepare_program(program_text, name_ + " program", options_.max_line_bytes);
  if (!program) return std::unexpected(note_failure(program.error()));
  auto link = opener_();
  if (!link) return std::unexpected(note_failure(link.error()));
  {
    std::lock_guard lock(mutex_);
    status_.link = "streaming";
    status_.last_error.clear();
  }
  auto session = std::make_unique<protocol::GrblStreamSession>(
      std::move(*link), protocol::grbl::Streamer(std::move(*program), options_));
  const protocol::GrblStreamSession* reports = session.get();  // lives as long as the job
  return std::make_unique<ObservedJob>(std::move(session),
                                       [this, reports](const protocol::StreamProgress& p) {
                                         if (auto report = reports->last_status())
                                           note_status(*report);  // the last one is kept after
                                         std::lock_guard lock(mutex_);
                                         status_.controller_state = p.machine_state;
                                         if (protocol::is_terminal(p.state))
                                           note_stream_end(status_, p);
                                       });
}

Result<std::unique_ptr<MachineLink>> make_machine_link(const MachineConfig& m) {
  protocol::grbl::StreamerOptions options;
  switch (m.transport.kind) {
    case TransportKind::serial: {
      auto device = m.transport.device;
      protocol::SerialOptions serial;
      serial.baud = static_cast<unsigned>(m.transport.baud);
      return std::make_unique<GrblLink>(
          m.name, [device, serial]() { return protocol::open_serial_port(device, serial); },
          options);
    }
    case TransportKind::tcp: {
      protocol::HostPort address{m.transport.host, static_cast<unsigned short>(m.transport.port)};
      return std::make_unique<GrblLink>(
          m.name, [address]() { return protocol::connect_tcp(address); }, options);
    }
    case TransportKind::sim:
      return make_sim_link(m);
    case TransportKind::modbus_tcp:
    case TransportKind::modbus_rtu:
      return make_modbus_link(m);
  }
  return fail(ErrorCode::internal, "unknown transport");
}

}  // namespace basso::server
