// `basso sim modbus`: the simulated Modbus controller (basso/sim/modbus_simulator.h) on the
// command line, with its fault injection as flags. Runs until SIGINT or SIGTERM.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include "args.h"
#include "basso/protocol/modbus_master.h"
#include "basso/sim/modbus_simulator.h"
#include "interrupt.h"
#include "modbus_cli.h"

namespace basso::cli {
namespace {

constexpr const char* kName = "sim modbus";

ArgParser sim_modbus_parser() {
  ArgParser p("basso sim modbus --tcp HOST:PORT | --rtu [options]",
              "Serves the simulated Modbus controller of the basso line-streaming protocol\n"
              "(docs/modbus.md) on Modbus TCP, or Modbus RTU on a new pseudo-terminal whose path\n"
              "is printed. Lines execute with the motion model at --speed times real time and\n"
              "are counted; faults can be injected. Stops on SIGINT/SIGTERM.");
  p.positionals(0, 0)
      .option("tcp", "HOST:PORT", "listen on Modbus TCP (e.g. 127.0.0.1:1502; port 0 = any free)")
      .flag("rtu", "serve Modbus RTU on a new pty (its path is printed)")
      .option("unit", "N", "unit id, 1..247 (default 1)")
      .option("slots", "N", "slot ring size, power of two 1..64 (default 16)")
      .option("speed", "F",
              "motion speed factor (10 or 10x = ten times real time, 0 = instant; "
              "default 1)")
      .option("drop", "RATIO", "fraction of responses dropped after applying, 0..1 (default 0)")
      .option("busy", "RATIO", "fraction answered SERVER BUSY (0x06), 0..1 (default 0)")
      .option("delay-ms", "MS", "delay before every reply, ms (default 0)")
      .option("disconnect-every", "N", "drop the connection on every N-th request (default never)")
      .option("error-at", "K", "the K-th executed line fails (default never)")
      .option("error-code", "N", "error number for --error-at (default 3)")
      .option("seed", "S", "random seed for --drop/--busy (default 1)");
  return p;
}

// "HOST:PORT" with port 0..65535.
Result<std::pair<std::string, int>> parse_endpoint_allowing_zero(const std::string& text) {
  if (text.ends_with(":0")) return std::pair<std::string, int>{text.substr(0, text.size() - 2), 0};
  auto endpoint = protocol::modbus::parse_modbus_tcp_endpoint(text);
  if (!endpoint) {
    Error e = endpoint.error();
    e.field = "--tcp";
    return std::unexpected(e);
  }
  return std::pair<std::string, int>{endpoint->host, endpoint->port};
}

Result<double> ratio(const ParsedArgs& a, const std::string& name) {
  auto v = a.number(name, 0.0);
  if (v && (*v < 0 || *v > 1)) {
    Error e{ErrorCode::invalid_argument,
            "must be within 0..1 (got " + a.get(name).value_or("") + ")"};
    e.field = "--" + name;
    return std::unexpected(e);
  }
  return v;
}

Result<sim::ModbusSimulatorOptions> options_from(const ParsedArgs& a) {
  sim::ModbusSimulatorOptions o;
  if (a.has("tcp") == a.has("rtu")) {
    return fail(ErrorCode::invalid_argument, "give exactly one of --tcp HOST:PORT or --rtu");
  }
  if (auto tcp = a.get("tcp")) {
    // Port 0 (any free port) is allowed here, unlike a master's endpoint.
    auto endpoint = parse_endpoint_allowing_zero(*tcp);
    if (!endpoint) return std::unexpected(endpoint.error());
    o.tcp_host = endpoint->first;
    o.tcp_port = endpoint->second;
  }
  o.rtu = a.has("rtu");
  auto unit = a.integer("unit", 1);
  auto slots = a.integer("slots", 16);
  // "10x" as in `basso sim grbl --speed 10x`, or a plain number.
  ParsedArgs speed_args = a;
  if (auto text = a.get("speed"); text && text->ends_with('x')) {
    speed_args.values["speed"] = text->substr(0, text->size() - 1);
  }
  auto speed = speed_args.number("speed", 1.0);
  auto drop = ratio(a, "drop");
  auto busy = ratio(a, "busy");
  auto delay = a.integer("delay-ms", 0);
  auto every = a.integer("disconnect-every", 0);
  auto error_at = a.integer("error-at", 0);
  auto error_code = a.integer("error-code", 3);
  auto seed = a.integer("seed", 1);
  for (const Result<double>* r : {&speed, &drop, &busy}) {
    if (!*r) return std::unexpected(r->error());
  }
  for (const Result<int>* r : {&unit, &slots, &delay, &every, &error_at, &error_code, &seed}) {
    if (!*r) return std::unexpected(r->error());
  }
  if (*delay < 0 || *every < 0 || *error_at < 0 || *error_code < 0 || *error_code > 65535) {
    return fail(ErrorCode::invalid_argument,
                "--delay-ms, --disconnect-every, --error-at must be >= 0, --error-code 0..65535");
  }
  o.unit_id = *unit;
  o.slot_count = *slots;
  o.speed_factor = *speed;
  o.faults.drop_response_ratio = *drop;
  o.faults.busy_ratio = *busy;
  o.faults.reply_delay = std::chrono::milliseconds(*delay);
  o.faults.disconnect_every = *every;
  o.faults.error_at_line = static_cast<std::uint32_t>(*error_at);
  o.faults.error_code = static_cast<std::uint16_t>(*error_code);
  o.faults.seed = static_cast<std::uint64_t>(*seed);
  return o;
}

}  // namespace

int run_sim_modbus(std::span<const std::string> args) {
  auto parsed = sim_modbus_parser().parse_or_help(args, kName);
  if (!parsed) return parsed.error();
  auto options = options_from(*parsed);
  if (!options) return report_error(kName, options.error());
  sim::ModbusSimulator simulator(*options);
  if (auto started = simulator.start(); !started) return report_error(kName, started.error());
  std::cout << (options->rtu ? simulator.pty_path() : simulator.describe()) << std::endl;
  OperatorSignals signals(/*hold_and_resume=*/false);  // kept until the simulator stopped
  signals.wait_for_stop();
  simulator.stop();
  const auto stats = simulator.stats();
  std::cerr << "basso sim modbus: " << simulator.executed_lines().size() << " lines executed, "
            << stats.requests << " requests, " << stats.dropped_responses << " dropped, "
            << stats.busy_responses << " busy, " << stats.disconnects << " disconnects\n";
  return 0;
}

}  // namespace basso::cli
