// `basso stream PROGRAM.nc --port DEV [--baud B] | --tcp HOST:PORT`: streams G-code to a GRBL 1.1
// controller and prints a final report; the driver loop (keys, signals, progress bar, the
// controller-error policy) is cli/stream_driver.h, shared with the Modbus branch
// (--modbus-tcp / --modbus-rtu, stream_modbus.cpp).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <thread>

#include "args.h"
#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/simulate/machine_profile.h"
#include "basso/cam/simulate/run_time_planner.h"
#include "basso/protocol/serial_port_stream.h"
#include "basso/protocol/stream_session.h"
#include "basso/protocol/tcp_stream.h"
#include "line_time_estimate.h"
#include "modbus_cli.h"
#include "progress_bar.h"
#include "stream_driver.h"

namespace basso::cli {
namespace {

using namespace std::chrono_literals;
namespace pr = protocol;

ArgParser stream_parser() {
  ArgParser p(
      "basso stream PROGRAM.nc (--port DEV [--baud B] | --tcp HOST:PORT | --modbus-tcp "
      "HOST:PORT | --modbus-rtu DEV) [options]",
      "Streams a G-code program to a GRBL 1.1 controller by character counting (grbl's\n"
      "stream.py method). On a terminal: a progress bar; keys h = feed hold, r = resume\n"
      "(also after a controller error), a = abort, +/-/= feed override +10 %/-10 %/100 %.\n"
      "Signals: SIGUSR1 hold, SIGUSR2 resume, Ctrl-C / SIGTERM abort (feed hold, then\n"
      "soft reset). Never resumes on its own.\n"
      "On a controller error (error:N) the machine is feed-held at once. Then, with standard\n"
      "input a terminal, it waits for the operator (r / SIGUSR2 = skip the line and go on,\n"
      "a / Ctrl-C = abort); without one nobody can answer, so it names the line, aborts\n"
      "(soft reset: GRBL stops the spindle) and exits 3. --on-error pause always waits,\n"
      "--on-error abort never does.\n"
      "Exit 0 when done, 3 on a machine or link failure, 4 when aborted, 2 for bad input.\n"
      "--modbus-tcp / --modbus-rtu stream over the basso Modbus protocol (see its --help).");
  p.positionals(1, 1)
      .option("port", "DEV", "serial device of the controller, e.g. /dev/ttyUSB0")
      .option("baud", "B", "serial bits per second (default 115200)")
      .option("tcp", "HOST:PORT", "controller behind a TCP serial bridge (ser2net) or a simulator")
      .flag("check", "GRBL check mode ($C): the controller parses every line without moving")
      .flag("send-and-wait", "send one line at a time, each after the previous ok (slow)")
      .option("poll-ms", "MS", "status poll period, ms (default 200 = 5 Hz; 0 = no polling)")
      .option("reply-timeout-s", "S", "give up when the controller is silent this long (default 5)")
      .option("on-error", "WHAT",
              "on error:N: pause (wait for the operator) or abort (exit 3); default: pause with a\n"
              "terminal on standard input, abort without one")
      .option("machine", "JSON", "machine profile for the time estimate (config/machines/*.json)")
      .flag("quiet", "no progress bar");
  return p;
}

Result<protocol::grbl::StreamerOptions> streamer_options(const ParsedArgs& a) {
  pr::grbl::StreamerOptions o;
  o.check_mode = a.flags.count("check") > 0;
  if (a.flags.count("send-and-wait")) o.method = pr::grbl::StreamMethod::send_and_wait;
  auto poll = a.integer("poll-ms", 200);
  if (!poll) return std::unexpected(poll.error());
  if (*poll < 0 || (*poll > 0 && *poll < 50))
    return fail(ErrorCode::invalid_argument, "--poll-ms must be 0 (off) or >= 50 (at most 20 Hz)");
  o.status_poll_interval = std::chrono::milliseconds(*poll);
  auto timeout = a.number("reply-timeout-s", 5);
  if (!timeout) return std::unexpected(timeout.error());
  if (*timeout <= 0) return fail(ErrorCode::invalid_argument, "--reply-timeout-s must be > 0");
  o.reply_timeout = std::chrono::milliseconds(static_cast<long>(*timeout * 1000));
  if (*poll == 0 && *timeout < 60) o.reply_timeout = 60s;  // oks may take a whole long move
  return o;
}

Result<std::unique_ptr<pr::ByteStream>> open_link(const ParsedArgs& a) {
  if (a.has("port") == a.has("tcp"))
    return fail(ErrorCode::invalid_argument, "give exactly one of --port DEV or --tcp HOST:PORT");
  if (a.has("tcp")) {
    auto address = pr::parse_host_port(a.value("tcp"));
    if (!address) return std::unexpected(address.error());
    return pr::connect_tcp(*address);
  }
  auto baud = a.integer("baud", 115200);
  if (!baud) return std::unexpected(baud.error());
  if (*baud <= 0) return fail(ErrorCode::invalid_argument, "--baud must be positive");
  return pr::open_serial_port(a.value("port"), {.baud = static_cast<unsigned>(*baud)});
}

std::string clock_text(double seconds) {
  const long s = std::lround(seconds);
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return text;
}

void print_report(const pr::StreamProgress& p, const std::string& link, unsigned baud) {
  std::printf("%s: %zu/%zu lines acknowledged, %llu bytes in %s on %s\n",
              std::string(to_string(p.state)).c_str(), p.lines_acked, p.lines_total,
              static_cast<unsigned long long>(p.bytes_sent), clock_text(p.elapsed_seconds).c_str(),
              link.c_str());
  if (baud > 0 && p.streaming_seconds > 0 && p.bytes_sent > 2048)  // small jobs fit the buffer
    std::printf("link use while streaming: %.1f %% of %u baud\n",
                100.0 * static_cast<double>(p.bytes_sent) / (p.streaming_seconds * baud / 10.0),
                baud);
  for (const auto& e : p.controller_errors)
    std::printf("controller: %s\n", e.error.message.c_str());
  if (p.fault) std::printf("%s\n", p.fault->error.to_string().c_str());
}

}  // namespace

int run_stream(std::span<const std::string> args) {
  auto parser = stream_parser();
  for (const auto& a : args)
    if (a == "--modbus-tcp" || a == "--modbus-rtu" || a.starts_with("--modbus-tcp=") ||
        a.starts_with("--modbus-rtu="))
      return run_stream_modbus(args);
  auto parsed = parser.parse_or_help(args, "stream");
  if (!parsed) return parsed.error();
  auto options = streamer_options(*parsed);
  if (!options) return report_error("stream", options.error());
  auto on_error = parse_on_error(parsed->get("on-error"), /*allow_continue=*/false);
  if (!on_error) return report_error("stream", on_error.error());
  if (parsed->has("port") == parsed->has("tcp"))
    return report_error("stream", Error{ErrorCode::invalid_argument,
                                        "give exactly one of --port DEV or --tcp HOST:PORT"});
  auto program = pr::load_program_file(parsed->positional[0]);
  if (!program) return report_error("stream", program.error());
  cam::MachineProfile profile;
  if (auto m = parsed->get("machine")) {
    auto loaded = cam::load_machine_profile(*m);
    if (!loaded) return report_error("stream", loaded.error());
    profile = *loaded;
  }
  estimate_line_times(*program, profile);
  auto link = open_link(*parsed);
  if (!link) return report_error("stream", link.error());
  unsigned baud = parsed->has("port") ? static_cast<unsigned>(*parsed->integer("baud", 115200)) : 0;
  const bool show_bar = progress_bar_wanted(*parsed);
  pr::GrblStreamSession session(std::move(*link),
                                pr::grbl::Streamer(std::move(*program), *options));
  ProgressBar bar(show_bar, 0ms);  // the driver's job.wait() already paces the loop
  const DriveResult result = drive_stream(session, bar, *on_error);
  print_report(reported_progress(result), session.link_description(), baud);
  return stream_exit_status(result, options->check_mode);
}

}  // namespace basso::cli
