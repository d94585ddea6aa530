// The thin clients against a bassod child process: `basso submit --start --follow` to done,
// `basso jobs`, `basso job`, and the exit statuses of refused actions.
#include <gtest/gtest.h>

#include <cstdio>

#include "e2e/cli_process.h"
#include "e2e/daemon_process.h"
#include "server/test_util.h"

namespace basso::e2e {
namespace {

CliResult basso(const std::string& args) { return run_basso_line(args); }

TEST(DaemonCli, SubmitFollowToDoneThenListShowAndRefusedActions) {
  server::test::TempDir dir;
  dir.write("machines/router.json",
            R"({"name": "router", "transport": {"kind": "sim", "baud": 0, "sim_speedup": 500}})");
  auto config = dir.write(
      "bassod.json", R"({"listen": "127.0.0.1:0", "data_dir": "data", "machines_dir": "machines",
      "tools_file": ")" BASSO_SOURCE_DIR R"(/config/tools.json"})");
  auto program =
      dir.write("square.nc",
                "G21 G90\nM3 S10000\nG0 Z5\nG1 Z-1 F300\nG1 X20 F1200\nY20\nX0\nY0\nG0 Z5\nM5\n");
  DaemonProcess d(config, dir.path());
  const int port = d.start();
  ASSERT_GT(port, 0) << d.log();
  const std::string server = " --server http://127.0.0.1:" + std::to_string(port);

  auto submit = basso("submit " + program.string() + " --machine router --start --follow" + server);
  EXPECT_EQ(submit.exit_status, 0) << submit.output;
  EXPECT_NE(submit.output.find("job 1 submitted"), std::string::npos) << submit.output;
  EXPECT_NE(submit.output.find("100.0%  10/10 lines"), std::string::npos) << submit.output;
  EXPECT_NE(submit.output.find("done"), std::string::npos);

  auto jobs = basso("jobs" + server);
  EXPECT_EQ(jobs.exit_status, 0);
  EXPECT_NE(jobs.output.find("#1     done"), std::string::npos) << jobs.output;
  auto job = basso("job 1" + server);
  EXPECT_EQ(job.exit_status, 0);
  EXPECT_NE(job.output.find("started_at"), std::string::npos) << job.output;

  auto pause = basso("pause 1" + server);  // done: 409 → bad input exit status
  EXPECT_EQ(pause.exit_status, 2) << pause.output;
  EXPECT_NE(pause.output.find("cannot pause a job that is done"), std::string::npos)
      << pause.output;
  auto missing = basso("cancel 99" + server);
  EXPECT_EQ(missing.exit_status, 2);
  EXPECT_NE(missing.output.find("no job 99"), std::string::npos) << missing.output;
  auto dry = basso("submit " + program.string() + " --dry-run --follow" + server);
  EXPECT_EQ(dry.exit_status, 0) << dry.output;
  auto bad_spec = basso("submit " + program.string() + " --machine nowhere" + server);
  EXPECT_EQ(bad_spec.exit_status, 2);
  EXPECT_NE(bad_spec.output.find("machine: no machine named 'nowhere'"), std::string::npos)
      << bad_spec.output;
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait(), 0);
  auto down = basso("jobs" + server);
  EXPECT_EQ(down.exit_status, 3) << down.output;
  EXPECT_NE(down.output.find("is bassod running?"), std::string::npos) << down.output;
}

}  // namespace
}  // namespace basso::e2e
