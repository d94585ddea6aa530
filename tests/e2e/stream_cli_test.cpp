// End to end: the built `basso stream` program sends G-code over real loopback sockets to the
// built simulators — `basso sim grbl --tcp` (character counting, GRBL check mode) and
// `basso sim modbus --tcp` (the basso Modbus line protocol) — each simulator a child process that
// is stopped (SIGTERM, then SIGKILL) when the test ends. A dead port is a link failure, exit 3.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <regex>
#include <string>

#include "core/image_files.h"
#include "e2e/cli_process.h"

namespace basso {
namespace {

using e2e::BackgroundBasso;
using e2e::CliResult;
using e2e::expect_cli_failure;
using e2e::run_basso;

// A ~200-line raster: 2 header lines, 196 feeds, retract and end.
std::string raster_program() {
  std::string p = "G21 G90 G94\nG0 Z5\nG0 X0 Y0\nG1 Z-0.5 F400\n";
  for (int i = 0; i < 196; ++i)
    p += "G1 X" + std::to_string(i % 2 ? 0 : 20) + " Y" + std::to_string(i / 2) + ".5 F1200\n";
  return p + "G0 Z5\nM30\n";
}
constexpr int kRasterLines = 202;

// The port of a "HOST:PORT" or "modbus-tcp HOST:PORT unit N" line; 0 when there is none.
int port_of(const std::string& line) {
  const auto colon = line.rfind(':');
  return colon == std::string::npos ? 0 : std::atoi(line.c_str() + colon + 1);
}

// A loopback port where nothing listens (bound, then closed again).
int dead_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t size = sizeof a;
  EXPECT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  EXPECT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &size), 0);
  ::close(fd);
  return ntohs(a.sin_port);
}

TEST(StreamCli, GrblSimulatorAcknowledgesEveryLine) {
  test::TempDir dir;
  test::write_file(dir.file("prog.nc"), raster_program());
  BackgroundBasso sim({"sim", "grbl", "--tcp", "127.0.0.1:0", "--speed", "0"});
  const auto endpoint = sim.read_line();
  ASSERT_TRUE(endpoint) << "the simulator printed no endpoint";
  const int port = port_of(*endpoint);
  ASSERT_GT(port, 0) << *endpoint;

  const CliResult r =
      run_basso({"stream", dir.file("prog.nc"), "--tcp", "127.0.0.1:" + std::to_string(port)},
                std::chrono::seconds(20));
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const std::string all = std::to_string(kRasterLines) + "/" + std::to_string(kRasterLines);
  EXPECT_NE(r.output.find("done: " + all + " lines acknowledged"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("on tcp 127.0.0.1:" + std::to_string(port)), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("controller: "), std::string::npos) << r.output;

  EXPECT_EQ(sim.stop(), 0) << "the simulator ends cleanly on SIGTERM";
  // Every program line, plus the streamer's closing sync dwell (G4P0.01, grbl_streamer_flow.cpp).
  EXPECT_NE(sim.rest().find("lines executed " + std::to_string(kRasterLines + 1) + ", errors 0"),
            std::string::npos)
      << sim.rest();
}

TEST(StreamCli, GrblSimulatorOnAPseudoTerminal) {
  test::TempDir dir;
  test::write_file(dir.file("prog.nc"), raster_program());
  BackgroundBasso sim({"sim", "grbl", "--pty", "--speed", "0"});
  const auto device = sim.read_line();
  ASSERT_TRUE(device) << "the simulator printed no pty path";
  ASSERT_TRUE(device->starts_with("/dev/")) << *device;
  const CliResult r =
      run_basso({"stream", dir.file("prog.nc"), "--port", *device, "--baud", "115200"},
                std::chrono::seconds(20));
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("done: " + std::to_string(kRasterLines) + "/" +
                          std::to_string(kRasterLines) + " lines acknowledged"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(*device + " @ 115200"), std::string::npos) << r.output;
}

TEST(StreamCli, CheckModeNamesTheRejectedLine) {
  test::TempDir dir;
  test::write_file(dir.file("unsupported.nc"), "G21 G90\nG1 X1 F100\nG1 X2 Q5\nG0 Z5\nM30\n");
  BackgroundBasso sim({"sim", "grbl", "--tcp", "127.0.0.1:0", "--speed", "0"});
  const auto endpoint = sim.read_line();
  ASSERT_TRUE(endpoint);
  const CliResult r =
      run_basso({"stream", dir.file("unsupported.nc"), "--tcp", *endpoint, "--check"},
                std::chrono::seconds(20));
  EXPECT_EQ(r.exit_status, 2) << "a program GRBL rejects is bad input: " << r.output;
  EXPECT_NE(r.output.find("error:20"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("on line 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1 line(s) rejected"), std::string::npos) << r.output;
}

// Issue #10, item 3: with standard input not a terminal (here /dev/null) nobody can answer a
// controller error, so `basso stream` feed-holds, names the line, aborts (soft reset: GRBL stops
// the spindle) and exits 3 — it used to hold forever. The time limit only guards against that hang.
void expect_unattended_abort(const CliResult& r, const std::string& program) {
  EXPECT_EQ(r.exit_status, 3) << r.output;
  // The simulator's error@K counts every line it received (the streamer's own `$I` too).
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(program + ":([0-9]+): error:20")))
      << r.output;
  EXPECT_NE(r.output.find("no operator at a terminal: aborting"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stopped at line " + m[1].str() + " on the controller error"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("aborted: "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find(std::to_string(kRasterLines) + "/" + std::to_string(kRasterLines)),
            std::string::npos)
      << r.output;
}

TEST(StreamCliOnError, UnattendedControllerErrorAbortsOverTcp) {
  test::TempDir dir;
  test::write_file(dir.file("prog.nc"), raster_program());
  BackgroundBasso sim(
      {"sim", "grbl", "--tcp", "127.0.0.1:0", "--speed", "20", "--fault", "error@10:20"});
  const auto endpoint = sim.read_line();
  ASSERT_TRUE(endpoint);
  const CliResult r =
      run_basso({"stream", dir.file("prog.nc"), "--tcp", *endpoint}, std::chrono::seconds(20));
  expect_unattended_abort(r, dir.file("prog.nc"));
  EXPECT_EQ(sim.stop(), 0);
  EXPECT_EQ(sim.rest().find("lines executed " + std::to_string(kRasterLines)), std::string::npos)
      << sim.rest();
}

TEST(StreamCliOnError, UnattendedControllerErrorAbortsOnAPseudoTerminal) {
  test::TempDir dir;
  test::write_file(dir.file("prog.nc"), raster_program());
  BackgroundBasso sim({"sim", "grbl", "--pty", "--speed", "20", "--fault", "error@10:20"});
  const auto device = sim.read_line();
  ASSERT_TRUE(device && device->starts_with("/dev/")) << device.value_or("(none)");
  const CliResult r =
      run_basso({"stream", dir.file("prog.nc"), "--port", *device}, std::chrono::seconds(20));
  expect_unattended_abort(r, dir.file("prog.nc"));
}

// `--on-error pause` keeps the waiting behaviour without a terminal; SIGUSR2 continues with the
// next line. Issue #18, item 5: the job then ends done, exit 0 — not exit 2 with "check mode".
void expect_pause_then_resume(const std::vector<std::string>& link) {
  test::TempDir dir;
  test::write_file(dir.file("prog.nc"), raster_program());
  std::vector<std::string> args = {"stream", dir.file("prog.nc"), "--on-error", "pause"};
  args.insert(args.end(), link.begin(), link.end());
  BackgroundBasso stream(args, /*merge_stderr=*/true);
  std::string seen;
  for (auto line = stream.read_line(std::chrono::seconds(20)); line;
       line = stream.read_line(std::chrono::seconds(20))) {
    seen += *line + "\n";
    if (line->starts_with("paused (feed hold)")) break;
  }
  ASSERT_NE(seen.find("paused (feed hold): SIGUSR2 = continue with the next line"),
            std::string::npos)
      << seen;
  EXPECT_NE(seen.find(": error:20"), std::string::npos) << seen;
  stream.signal(SIGUSR2);
  EXPECT_EQ(stream.wait(std::chrono::seconds(20)), 0) << seen << stream.rest();
  EXPECT_NE(stream.rest().find("done: " + std::to_string(kRasterLines) + "/" +
                               std::to_string(kRasterLines)),
            std::string::npos)
      << stream.rest();
  EXPECT_NE(stream.rest().find("done after the operator continued past 1 rejected line(s)"),
            std::string::npos)
      << stream.rest();
  EXPECT_EQ(stream.rest().find("check mode"), std::string::npos) << stream.rest();
}

TEST(StreamCliOnError, PauseWaitsForTheOperatorOverTcp) {
  BackgroundBasso sim(
      {"sim", "grbl", "--tcp", "127.0.0.1:0", "--speed", "0", "--fault", "error@10:20"});
  const auto endpoint = sim.read_line();
  ASSERT_TRUE(endpoint);
  expect_pause_then_resume({"--tcp", *endpoint});
}

TEST(StreamCliOnError, PauseWaitsForTheOperatorOnAPseudoTerminal) {
  BackgroundBasso sim({"sim", "grbl", "--pty", "--speed", "0", "--fault", "error@10:20"});
  const auto device = sim.read_line();
  ASSERT_TRUE(device && device->starts_with("/dev/"));
  expect_pause_then_resume({"--port", *device});
}

TEST(StreamCliErrors, NothingListeningIsALinkFailure) {
  test::TempDir dir;
  test::write_file(dir.file("prog.nc"), raster_program());
  const std::string where = "127.0.0.1:" + std::to_string(dead_port());
  expect_cli_failure(run_basso({"stream", dir.file("prog.nc"), "--tcp", where}), 3,
                     "cannot connect");
  expect_cli_failure(
      run_basso({"stream", dir.file("prog.nc"), "--modbus-tcp", where, "--retries", "2"}), 3,
      "cannot connect");
}

TEST(StreamCliErrors, BadInputIsExitTwo) {
  test::TempDir dir;
  test::write_file(dir.file("prog.nc"), raster_program());
  expect_cli_failure(run_basso({"stream", dir.file("none.nc"), "--tcp", "127.0.0.1:1"}), 2,
                     dir.file("none.nc"));
  expect_cli_failure(run_basso({"stream", dir.file("prog.nc")}), 2,
                     "give exactly one of --port DEV or --tcp");
  expect_cli_failure(
      run_basso({"stream", dir.file("prog.nc"), "--tcp", "127.0.0.1:1", "--poll-ms", "10"}), 2,
      "--poll-ms");
  expect_cli_failure(run_basso({"stream", dir.file("prog.nc"), "--modbus-tcp", "127.0.0.1:1",
                                "--on-error", "skip"}),
                     2, "--on-error");
  expect_cli_failure(
      run_basso({"stream", dir.file("prog.nc"), "--tcp", "127.0.0.1:1", "--on-error", "skip"}), 2,
      "--on-error must be pause or abort");
  expect_cli_failure(run_basso({"sim", "grbl", "--tcp", "nowhere"}), 2, "--tcp wants HOST:PORT");
  expect_cli_failure(run_basso({"sim", "modbus"}), 2,
                     "give exactly one of --tcp HOST:PORT or --rtu");
}

TEST(StreamCli, ModbusSimulatorExecutesEveryLine) {
  test::TempDir dir;
  test::write_file(dir.file("prog.nc"), raster_program());
  BackgroundBasso sim({"sim", "modbus", "--tcp", "127.0.0.1:0", "--speed", "0"});
  const auto endpoint = sim.read_line();
  ASSERT_TRUE(endpoint) << "the simulator printed no endpoint";
  const int port = port_of(endpoint->substr(0, endpoint->rfind(" unit")));
  ASSERT_GT(port, 0) << *endpoint;

  const CliResult r = run_basso(
      {"stream", dir.file("prog.nc"), "--modbus-tcp", "127.0.0.1:" + std::to_string(port)},
      std::chrono::seconds(20));
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const std::string all = std::to_string(kRasterLines);
  EXPECT_NE(r.output.find("stream done: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("lines: " + all + "/" + all + " taken, " + all + " executed"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("fault: "), std::string::npos) << r.output;
}

TEST(StreamCli, ModbusControllerErrorStopsTheJob) {
  test::TempDir dir;
  test::write_file(dir.file("prog.nc"), raster_program());
  BackgroundBasso sim(
      {"sim", "modbus", "--tcp", "127.0.0.1:0", "--speed", "0", "--error-at", "10"});
  const auto endpoint = sim.read_line();
  ASSERT_TRUE(endpoint);
  const int port = port_of(endpoint->substr(0, endpoint->rfind(" unit")));
  const CliResult r = run_basso(
      {"stream", dir.file("prog.nc"), "--modbus-tcp", "127.0.0.1:" + std::to_string(port)},
      std::chrono::seconds(20));
  // --on-error abort (the default): the job stops at the rejected line, a machine failure.
  EXPECT_EQ(r.exit_status, 3) << r.output;
  EXPECT_NE(r.output.find("fault: " + dir.file("prog.nc") +
                          ":10: modbus controller rejected a line with error 3"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find(std::to_string(kRasterLines) + " executed"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace basso
