// bassod's dry run of a rough + finish job: report.json says each operation carved with its own
// tool (the rough's flat, then the finish's ball), not the last operation's bit for everything.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "e2e/daemon_process.h"
#include "server/test_util.h"

namespace basso::e2e {
namespace {

std::string run_basso_shell(const std::string& args, int& status) {
  const std::string cmd = BASSO_BINARY_DIR "/cli/basso " + args + " 2>&1";
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int st = ::pclose(p);
  status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

TEST(DaemonDryRun, EachOperationCarvesWithItsOwnTool) {
  server::test::TempDir dir;
  auto config = dir.write(
      "bassod.json", R"({"listen": "127.0.0.1:0", "data_dir": "data", "machines_dir": "machines",
      "tools_file": ")" BASSO_SOURCE_DIR R"(/config/tools.json"})");
  dir.write("machines/.keep", "");
  auto spec = dir.write("job.json", R"({
    "name": "two tools",
    "bas_relief": {"width_mm": 30, "pitch_mm": 0.25, "depth_mm": 3},
    "stock": {"width_mm": 40, "height_mm": 40, "thickness_mm": 10},
    "relief": {"x_mm": 5, "y_mm": 5, "top_offset_mm": 2},
    "operations": [
      {"name": "rough", "strategy": "rough", "tool": "flat6", "stepdown_mm": 1},
      {"name": "finish", "strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 0.8}
    ]
  })");
  DaemonProcess d(config, dir.path());
  const int port = d.start();
  ASSERT_GT(port, 0) << d.log();
  int status = -1;
  const std::string out = run_basso_shell(
      std::string("submit ") + BASSO_SOURCE_DIR "/examples/emblem.png --spec " + spec.string() +
          " --dry-run --follow --server http://127.0.0.1:" + std::to_string(port),
      status);
  ASSERT_EQ(status, 0) << out << d.log();

  std::ifstream in(dir.path() / "data/jobs/1/report.json");
  std::stringstream text;
  text << in.rdbuf();
  const auto report = nlohmann::json::parse(text.str(), nullptr, false);
  ASSERT_FALSE(report.is_discarded()) << text.str();
  EXPECT_EQ(report["dry_run_tools"], nlohmann::json::array({"flat6", "ball3.175"}))
      << report.dump(2);
  // The relief was shaped for the finishing operation's ball (docs/relief.md, tool-aware).
  EXPECT_EQ(report["relief"]["finishing_tool"], "ball3.175") << report["relief"].dump();
  EXPECT_NEAR(report["relief"]["tool_radius_mm"].get<double>(), 3.175 / 2, 1e-9);
  const auto& ops = report["dry_run"]["operations"];
  ASSERT_EQ(ops.size(), 2u) << report.dump(2);
  EXPECT_EQ(ops[0]["name"], "rough");
  EXPECT_EQ(ops[0]["tool"], "flat6");
  EXPECT_EQ(ops[0]["tool_number"], 1);
  EXPECT_GT(ops[0]["moves"].get<int>(), 10);
  EXPECT_EQ(ops[1]["name"], "finish");
  EXPECT_EQ(ops[1]["tool"], "ball3.175");
  EXPECT_EQ(ops[1]["tool_number"], 2);
  // The ball finish after the flat rough: no gouge in the carved relief.
  EXPECT_LT(report["dry_run"]["target"]["max_gouge_mm"].get<double>(), 0.05)
      << report["dry_run"]["target"].dump();
  d.signal(SIGTERM);
  EXPECT_EQ(d.wait(), 0) << d.log();
}

}  // namespace
}  // namespace basso::e2e
