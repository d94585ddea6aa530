// `basso stream PROGRAM --modbus-tcp HOST:PORT | --modbus-rtu DEV`: the Modbus branch of
// `basso stream` — a ModbusStreamSession (basso/protocol/modbus_stream_session.h) driven by the
// same loop as GRBL (cli/stream_driver.h: keys, signals, progress bar, the controller-error
// policy), then the Modbus report (link statistics).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <string>

#include "args.h"
#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/simulate/machine_profile.h"
#include "basso/cam/simulate/run_time_planner.h"
#include "basso/protocol/modbus_master.h"
#include "basso/protocol/modbus_stream_session.h"
#include "basso/protocol/stream_program.h"
#include "line_time_estimate.h"
#include "modbus_cli.h"
#include "progress_bar.h"
#include "stream_driver.h"

namespace basso::cli {
namespace {

namespace mb = protocol::modbus;
using namespace std::chrono_literals;
constexpr const char* kName = "stream";

ArgParser stream_modbus_parser() {
  ArgParser p(
      "basso stream PROGRAM --modbus-tcp HOST:PORT | --modbus-rtu DEV [options]",
      "Streams a G-code program to a controller speaking the basso Modbus line protocol\n"
      "(docs/modbus.md). On a terminal: a progress bar; keys h = hold, r = resume (also\n"
      "after a rejected line), a = abort. SIGUSR1 = hold, SIGUSR2 = resume, Ctrl-C /\n"
      "SIGTERM = abort (hold, then reset). A rejected line holds the job: with a terminal on\n"
      "standard input it waits for the operator, without one it aborts and exits 3.\n"
      "Exit 0 when every line executed, 3 on a machine or link failure, 4 when aborted,\n"
      "2 for bad input.");
  p.positionals(1, 1)
      .option("modbus-tcp", "HOST:PORT", "Modbus TCP controller")
      .option("modbus-rtu", "DEV", "Modbus RTU controller on a serial device")
      .option("baud", "B", "RTU bits per second (default 115200)")
      .option("unit", "N", "unit id (default 1)")
      .option("timeout-ms", "MS", "response timeout, ms (default 100)")
      .option("retries", "N", "failed transactions in a row before giving up (default 12)")
      .option("lines-per-write", "N", "most lines per transaction, 1..8 (default 8)")
      .flag("fc16", "write with FC16 and read with FC03 instead of one FC23 round trip")
      .option("on-error", "WHAT",
              "when the controller rejects a line: pause (wait for the operator), abort (exit 3)\n"
              "or continue (skip it); default: pause with a terminal on stdin, abort without one")
      .option("machine", "JSON", "machine profile for the time estimate (config/machines/*.json)")
      .flag("quiet", "no progress bar");
  return p;
}

Result<mb::ModbusMasterOptions> options_from(const ParsedArgs& a) {
  mb::ModbusMasterOptions o;
  if (a.has("modbus-tcp") == a.has("modbus-rtu")) {
    return fail(ErrorCode::invalid_argument, "give exactly one of --modbus-tcp or --modbus-rtu");
  }
  auto unit = a.integer("unit", 1);
  auto baud = a.integer("baud", 115200);
  auto timeout = a.integer("timeout-ms", 100);
  auto retries = a.integer("retries", 12);
  auto per_write = a.integer("lines-per-write", 8);
  for (const Result<int>* r : {&unit, &baud, &timeout, &retries, &per_write}) {
    if (!*r) return std::unexpected(r->error());
  }
  if (*timeout < 1 || *retries < 1 || *per_write < 1 || *per_write > 8 || *baud < 1) {
    return fail(ErrorCode::invalid_argument,
                "--timeout-ms, --retries, --baud must be >= 1 and --lines-per-write 1..8");
  }
  if (auto tcp = a.get("modbus-tcp")) {
    auto endpoint = mb::parse_modbus_tcp_endpoint(*tcp, *unit);
    if (!endpoint) return std::unexpected(endpoint.error());
    o.endpoint = *endpoint;
  } else {
    o.endpoint = mb::modbus_rtu_endpoint(a.value("modbus-rtu"), *baud, *unit);
  }
  o.response_timeout = std::chrono::milliseconds(*timeout);
  o.max_attempts = *retries;
  o.stream.max_lines_per_write = *per_write;
  o.stream.write_and_read = !a.has("fc16");
  return o;
}

void print_report(const protocol::StreamProgress& p, const mb::ModbusStreamReport& r,
                  const std::string& where) {
  std::cout << "stream " << to_string(p.state) << ": " << where << "\n"
            << "  lines: " << p.lines_acked << "/" << p.lines_total << " taken, "
            << r.lines_executed << " executed, " << r.lines_rewritten << " re-sent\n"
            << "  time: " << r.elapsed_seconds << " s, " << r.lines_per_second << " lines/s\n"
            << "  link: " << r.link.transactions << " transactions, " << r.link.timeouts
            << " timeouts, " << r.link.busy_responses << " busy, " << r.link.reconnects
            << " reconnects, " << r.link.request_bytes << " bytes sent\n";
  if (p.fault) std::cout << "  fault: " << p.fault->error.to_string() << "\n";
}

}  // namespace

int run_stream_modbus(std::span<const std::string> args) {
  auto parsed = stream_modbus_parser().parse_or_help(args, kName);
  if (!parsed) return parsed.error();
  auto options = options_from(*parsed);
  if (!options) return report_error(kName, options.error());
  auto on_error = parse_on_error(parsed->get("on-error"), /*allow_continue=*/true);
  if (!on_error) return report_error(kName, on_error.error());
  auto program = protocol::load_program_file(parsed->positional[0], mb::kSlotPayloadChars + 1);
  if (!program) return report_error(kName, program.error());
  cam::MachineProfile profile;
  if (auto m = parsed->get("machine")) {
    auto loaded = cam::load_machine_profile(*m);
    if (!loaded) return report_error(kName, loaded.error());
    profile = *loaded;
  }
  estimate_line_times(*program, profile);
  ProgressBar bar(progress_bar_wanted(*parsed), 0ms);  // the driver's job.wait() paces the loop
  mb::ModbusStreamSession session(*options, std::move(*program));
  const DriveResult result = drive_stream(session, bar, *on_error);
  const auto report = session.report();
  if (!report)
    return report_error(kName, result.progress.fault
                                   ? result.progress.fault->error
                                   : Error{ErrorCode::internal, "no stream report"});
  print_report(reported_progress(result), *report, session.link_description());
  return stream_exit_status(result, /*check_mode=*/false);
}

}  // namespace basso::cli
