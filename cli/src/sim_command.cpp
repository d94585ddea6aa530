// `basso sim grbl [--pty | --tcp HOST:PORT] [--speed 10x] [--baud B] [--fault SPEC,...]`: runs the
// simulated GRBL 1.1 controller until Ctrl-C / SIGTERM. The first line on stdout is where it
// listens (the pty path, or HOST:PORT) so scripts can read it. `basso sim modbus ...` is the
// Modbus simulator (sim_modbus.cpp).
#include <cstdio>
#include <iostream>

#include "args.h"
#include "basso/sim/grbl_simulator.h"
#include "interrupt.h"
#include "modbus_cli.h"

namespace basso::cli {
namespace {

ArgParser sim_grbl_parser() {
  ArgParser p(
      "basso sim grbl [--pty | --tcp HOST:PORT] [options]",
      "Runs a simulated GRBL 1.1 controller on a pseudo-terminal (default; open the printed\n"
      "path like a serial port) or a TCP port. 128-byte RX buffer that drops bytes on\n"
      "overflow, 15-block planner, motion timed by basso's GRBL planner model.\n"
      "Faults (--fault, comma-separated): error@K:N alarm@K:N alarm-at-s@T:N reset@K\n"
      "disconnect@K silent@K slow@MS split garble@K (K = G-code line since the link opened).");
  p.positionals(0, 0)
      .flag("pty", "listen on a new pseudo-terminal (the default)")
      .option("tcp", "HOST:PORT", "listen on TCP instead (port 0 = any free port)")
      .option("speed", "FACTOR",
              "motion time scale: 10x = ten times faster; 0 = instant (default 1x)")
      .option("baud", "B", "emulated wire rate, bit/s, 10 bits per byte; 0 = off (default 115200)")
      .option("fault", "SPECS", "faults to commit, comma-separated (see above)")
      .option("latency-ms", "MS", "reply latency of a USB-serial adapter, ms (default 0)")
      .option("max-rate", "MM_PER_MIN", "every axis' maximum rate (default 5000)")
      .option("accel", "MM_PER_S2", "every axis' acceleration (default 500)")
      .flag("alarm-at-start", "start locked in alarm, as GRBL with homing enabled");
  return p;
}

Result<double> parse_speed(std::string text) {
  if (text == "instant") return 0.0;
  if (!text.empty() && (text.back() == 'x' || text.back() == 'X')) text.pop_back();
  ParsedArgs a;
  a.values["speed"] = text;
  auto v = a.number("speed", 1);
  if (!v) return v;
  if (*v < 0) return fail(ErrorCode::invalid_argument, "--speed must be >= 0 (0 = instant)");
  return v;
}

Result<sim::GrblSimulatorOptions> sim_options(const ParsedArgs& a) {
  sim::GrblSimulatorOptions o;
  if (a.has("tcp")) {
    if (a.has("pty")) return fail(ErrorCode::invalid_argument, "give --pty or --tcp, not both");
    const std::string text = a.value("tcp");
    auto colon = text.rfind(':');
    ParsedArgs port;
    port.values["tcp"] = colon == std::string::npos ? "" : text.substr(colon + 1);
    auto number = port.integer("tcp", -1);
    if (colon == std::string::npos || !number || *number < 0 || *number > 65535)
      return fail(ErrorCode::invalid_argument,
                  "--tcp wants HOST:PORT (PORT 0..65535), got '" + text + "'");
    o.link = sim::SimLink::tcp;
    o.tcp_host = text.substr(0, colon);
    o.tcp_port = static_cast<std::uint16_t>(*number);
  }
  auto speed = parse_speed(a.get("speed").value_or("1"));
  if (!speed) return std::unexpected(speed.error());
  o.controller.speed = *speed;
  auto baud = a.integer("baud", 115200);
  if (!baud) return std::unexpected(baud.error());
  if (*baud < 0) return fail(ErrorCode::invalid_argument, "--baud must be >= 0 (0 = no emulation)");
  o.baud = static_cast<unsigned>(*baud);
  auto latency = a.number("latency-ms", 0);
  if (!latency) return std::unexpected(latency.error());
  if (*latency < 0 || *latency > 1000)
    return fail(ErrorCode::invalid_argument, "--latency-ms must be in 0..1000");
  o.reply_latency_ms = *latency;
  auto rate = a.number("max-rate", 5000);
  auto accel = a.number("accel", 500);
  if (!rate) return std::unexpected(rate.error());
  if (!accel) return std::unexpected(accel.error());
  if (*rate <= 0 || *accel <= 0)
    return fail(ErrorCode::invalid_argument, "--max-rate and --accel must be > 0");
  o.controller.max_rate_mm_per_min = *rate;
  o.controller.accel_mm_per_s2 = *accel;
  o.controller.alarm_at_power_on = a.flags.count("alarm-at-start") > 0;
  std::string specs = a.get("fault").value_or("");
  for (std::size_t start = 0; start < specs.size();) {
    auto comma = specs.find(',', start);
    std::string spec =
        specs.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!spec.empty())
      if (auto ok = sim::apply_fault_spec(spec, o.faults); !ok) return std::unexpected(ok.error());
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return o;
}

std::string speed_text(double speed) {
  char text[32];
  std::snprintf(text, sizeof text, "%gx", speed);
  return text;
}

int run_sim_grbl(std::span<const std::string> args) {
  auto parsed = sim_grbl_parser().parse_or_help(args, "sim grbl");
  if (!parsed) return parsed.error();
  auto options = sim_options(*parsed);
  if (!options) return report_error("sim grbl", options.error());
  sim::GrblSimulator simulator(*options);
  if (auto ok = simulator.start(); !ok) return report_error("sim grbl", ok.error());
  std::printf("%s\n", simulator.endpoint().c_str());
  std::fflush(stdout);
  std::fprintf(
      stderr, "GRBL 1.1 simulator on %s: %s baud emulated, speed %s; Ctrl-C stops it\n",
      simulator.endpoint().c_str(), options->baud ? std::to_string(options->baud).c_str() : "no",
      options->controller.speed > 0 ? speed_text(options->controller.speed).c_str() : "instant");
  OperatorSignals signals(/*hold_and_resume=*/false);  // kept until the simulator stopped
  signals.wait_for_stop();
  auto stats = simulator.stats();
  simulator.stop();
  std::printf(
      "lines executed %llu, errors %llu, RX overflow bytes %llu, bytes in %llu, out %llu, "
      "connections %d\n",
      static_cast<unsigned long long>(stats.controller.lines_executed),
      static_cast<unsigned long long>(stats.controller.errors_sent),
      static_cast<unsigned long long>(stats.controller.rx_overflow_bytes),
      static_cast<unsigned long long>(stats.wire_bytes_in),
      static_cast<unsigned long long>(stats.wire_bytes_out), stats.connections);
  return 0;
}

}  // namespace

int run_sim(std::span<const std::string> args) {
  if (args.empty() || args[0] == "--help") {
    std::cout << "usage: basso sim grbl [options] | basso sim modbus [options]\n\n"
                 "Runs a simulated machine controller; '<kind> --help' for its options.\n";
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "grbl") return run_sim_grbl(args.subspan(1));
  if (args[0] == "modbus") return run_sim_modbus(args.subspan(1));
  std::cerr << "basso sim: unknown simulator '" << args[0] << "' (grbl or modbus)\n";
  return 2;
}

}  // namespace basso::cli
