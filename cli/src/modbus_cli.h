#pragma once
// The Modbus branches of `basso sim` and `basso stream` (d2). The `sim` and `stream` commands
// dispatch here: `basso sim modbus ...` -> run_sim_modbus(args after "modbus"); `basso stream`
// with --modbus-tcp or --modbus-rtu -> run_stream_modbus(all of stream's args).

#include <span>
#include <string>

namespace basso::cli {

// `basso sim modbus --tcp HOST:PORT | --rtu [options]`: serves the simulated Modbus controller
// until SIGINT/SIGTERM; prints where it listens (the pty path for --rtu) on the first line.
int run_sim_modbus(std::span<const std::string> args);

// `basso stream PROGRAM --modbus-tcp HOST:PORT | --modbus-rtu DEV [options]`: streams a program
// over the basso Modbus line protocol with a progress bar and a final report. SIGUSR1 = hold,
// SIGUSR2 = resume, SIGINT/SIGTERM = abort.
int run_stream_modbus(std::span<const std::string> args);

}  // namespace basso::cli
