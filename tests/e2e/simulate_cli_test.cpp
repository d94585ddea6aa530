// End to end: the built `basso simulate` program dry-runs the G-code that `basso toolpath` made
// from a `basso relief` heightmap — carved preview, error map and JSON report on real files — and
// bad programs end with exit status 2 and a message giving file, line and column.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "core/image_files.h"
#include "e2e/cli_process.h"

namespace basso {
namespace {

namespace fs = std::filesystem;
using e2e::CliResult;
using e2e::expect_cli_failure;
using e2e::run_basso;

const std::string kPortrait = BASSO_SOURCE_DIR "/examples/portrait.png";
const std::string kTools = BASSO_SOURCE_DIR "/config/tools.json";
const std::string kMachine = BASSO_SOURCE_DIR "/config/machines/hobby-router.json";

bool is_png(const std::string& path) {
  return test::read_file(path).starts_with(std::string("\x89PNG\r\n\x1a\n", 8));
}

// DIR/relief.png (30 x 30 mm, 3 mm deep) and DIR/finish.nc, a ball3.175 raster finish of it.
void make_program(const test::TempDir& dir) {
  CliResult r = run_basso({"relief", kPortrait, "-o", dir.file("relief"), "--width-mm", "30",
                           "--pitch-mm", "0.2", "--depth-mm", "3"});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  r = run_basso({"toolpath", dir.file("relief.png"), "--tools", kTools, "--tool", "ball3.175",
                 "--stepover-mm", "0.3", "--quiet", "-o", dir.file("finish.nc")});
  ASSERT_EQ(r.exit_status, 0) << r.output;
}

TEST(SimulateCli, DryRunOfAFinishMatchesItsRelief) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(make_program(dir));
  const CliResult r = run_basso(
      {"simulate", dir.file("finish.nc"), "--stock-mm", "30x30x10", "--tools", kTools, "--tool",
       "ball3.175", "--target", dir.file("relief.png"), "--preview", dir.file("carved.png"),
       "--error-map", dir.file("error.png"), "--report", dir.file("report.json")});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  for (const char* words : {"tool ball3.175, machine grbl-defaults", "run time: ",
                            "vs target: max gouge", "warnings: 0 rapids into material"})
    EXPECT_NE(r.output.find(words), std::string::npos) << words << " in: " << r.output;
  EXPECT_TRUE(is_png(dir.file("carved.png")));
  EXPECT_TRUE(is_png(dir.file("error.png")));

  const auto report =
      nlohmann::json::parse(test::read_file(dir.file("report.json")), nullptr, false);
  ASSERT_FALSE(report.is_discarded()) << test::read_file(dir.file("report.json"));
  // Acceleration and corners only ever slow the machine down.
  EXPECT_GT(report["time_s"]["planned"].get<double>(), report["time_s"]["feed_only"].get<double>());
  EXPECT_GT(report["time_s"]["feed_only"].get<double>(), 0);
  EXPECT_GT(report["moves"]["feed"].get<int>(), 1000);
  EXPECT_GT(report["removed_volume_mm3"].get<double>(), 0);
  EXPECT_EQ(report["stock"]["cols"].get<int>(), 151) << "the target's grid";
  const auto& target = report["target"];
  ASSERT_TRUE(target.is_object());
  EXPECT_LT(target["max_gouge_mm"].get<double>(), 0.02)
      << "a ball-nose finish does not gouge its own relief";
  EXPECT_GT(target["within_tolerance_share"].get<double>(), 0.5);
  EXPECT_EQ(report["warning_counts"]["rapid_into_material"].get<int>(), 0);
  EXPECT_TRUE(report["warnings"].is_array());
}

// A rough (flat6, T1) + finish (ball3, T2) job as GRBL and as LinuxCNC G-code: each operation
// carves with the tool named for its T number, both dialects agree, and the result differs from
// carving everything with the rough's bit. One bare --tool is refused for a program that changes
// tools. (The last operation's bit alone carves nearly the same as this rough + finish: the finish
// reaches everything the rough did; tests/cam/dry_run_tools_test.cpp shows the difference.)
TEST(SimulateCli, MultiToolProgramCarvesEachOperationWithItsTool) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(make_program(dir));
  test::write_file(dir.file("two.json"), R"({
    "stock": {"width_mm": 30, "height_mm": 30, "thickness_mm": 10},
    "operations": [{"name": "rough", "strategy": "rough", "tool": "flat6", "stepdown_mm": 1.5},
                   {"name": "finish", "strategy": "raster-x", "tool": "ball3", "stepover_mm": 0.6}]
  })");
  for (const char* dialect : {"grbl", "linuxcnc"}) {
    CliResult r = run_basso({"toolpath", dir.file("relief.png"), "--tools", kTools, "--spec",
                             dir.file("two.json"), "--dialect", dialect, "--quiet", "-o",
                             dir.file(std::string(dialect) + ".nc")});
    ASSERT_EQ(r.exit_status, 0) << r.output;
  }
  auto simulate = [&](const std::string& program, std::vector<std::string> tools,
                      const std::string& report) {
    std::vector<std::string> args = {
        "simulate", dir.file(program), "--stock-mm",           "30x30x10", "--tools",
        kTools,     "--target",        dir.file("relief.png"), "--report", dir.file(report)};
    args.insert(args.end(), tools.begin(), tools.end());
    return run_basso(args);
  };
  auto report_of = [&](const std::string& name) {
    return nlohmann::json::parse(test::read_file(dir.file(name)), nullptr, false);
  };
  CliResult r = simulate("grbl.nc", {"--tool", "T1=flat6", "--tool", "T2=ball3"}, "grbl.json");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("tools T1=flat6, T2=ball3"), std::string::npos) << r.output;
  r = simulate("linuxcnc.nc", {"--tool", "T1=flat6,T2=ball3"}, "linuxcnc.json");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  r = simulate("grbl.nc", {"--tool", "T1=flat6", "--tool", "T2=flat6"}, "flat.json");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("tool flat6,"), std::string::npos) << r.output;

  const auto grbl = report_of("grbl.json"), lcnc = report_of("linuxcnc.json"),
             flat = report_of("flat.json");
  ASSERT_FALSE(grbl.is_discarded() || lcnc.is_discarded() || flat.is_discarded());
  std::map<std::string, std::set<int>> numbers_by_tool;
  for (const auto& op : grbl["operations"])
    if (op["moves"].get<int>() > 0)
      numbers_by_tool[op["tool"].get<std::string>()].insert(op["tool_number"].get<int>());
  EXPECT_EQ(numbers_by_tool,
            (std::map<std::string, std::set<int>>{{"flat6", {1}}, {"ball3", {2}}}));
  const double volume = grbl["removed_volume_mm3"].get<double>();
  EXPECT_NEAR(lcnc["removed_volume_mm3"].get<double>(), volume, 1e-3 * volume)
      << "GRBL and LinuxCNC agree";
  // The ball finish after the flat rough does not gouge the relief; the finish's path carved
  // with the flat (the rough's bit) would, and would remove more.
  EXPECT_LT(grbl["target"]["max_gouge_mm"].get<double>(), 0.02);
  EXPECT_GT(flat["target"]["max_gouge_mm"].get<double>(), 0.3);
  EXPECT_GT(flat["removed_volume_mm3"].get<double>(), volume * 1.02);

  expect_cli_failure(simulate("grbl.nc", {"--tool", "ball3"}, "x.json"), 2,
                     "--tool: the program changes tools (T1, T2): name each one");
  expect_cli_failure(simulate("grbl.nc", {"--tool", "T1=flat6"}, "x.json"), 2, "no tool for T2");
  expect_cli_failure(simulate("grbl.nc", {"--tool", "T1=flat6", "--tool", "T2=nosuch"}, "x.json"),
                     2, "unknown tool 'nosuch'");
  expect_cli_failure(simulate("grbl.nc", {"--tool", "2=ball3"}, "x.json"), 2,
                     "expected T<number>=NAME");
  // A bare tool fills in the T numbers not named.
  r = simulate("grbl.nc", {"--tool", "T1=flat6", "--tool", "ball3"}, "fill.json");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(report_of("fill.json")["removed_volume_mm3"].get<double>(), volume);
}

TEST(SimulateCli, MachineProfileAndGrblCheck) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(make_program(dir));
  CliResult r =
      run_basso({"simulate", dir.file("finish.nc"), "--stock-mm", "30x30x10", "--pitch-mm", "0.5",
                 "--tool-kind", "ball", "--tool-diameter-mm", "3.175", "--machine", kMachine,
                 "--quiet", "--report", dir.file("r.json")});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_TRUE(r.output.empty()) << r.output;
  const auto report = nlohmann::json::parse(test::read_file(dir.file("r.json")), nullptr, false);
  ASSERT_FALSE(report.is_discarded());
  EXPECT_TRUE(report["target"].is_null());
  EXPECT_EQ(report["stock"]["cols"].get<int>(), 61) << "30 mm at --pitch-mm 0.5";
  EXPECT_EQ(report["warning_counts"]["outside_travel"].get<int>(), 0);

  r = run_basso({"simulate", dir.file("finish.nc"), "--grbl-check"});
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find(", 0 GRBL would reject"), std::string::npos) << r.output;
  test::write_file(dir.file("g43.nc"), "G21 G90\nG0 Z5\nG43 H1\nM30\n");
  r = run_basso({"simulate", dir.file("g43.nc"), "--grbl-check"});
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find(dir.file("g43.nc") + ":3:"), std::string::npos) << r.output;
}

TEST(SimulateCliErrors, BadProgramsNameTheLine) {
  test::TempDir dir;
  const std::vector<std::string> tool = {"--tools", kTools, "--tool", "ball3"};
  auto simulate = [&](const std::string& name, const std::string& program) {
    test::write_file(dir.file(name), program);
    std::vector<std::string> args = {"simulate", dir.file(name)};
    args.insert(args.end(), tool.begin(), tool.end());
    return run_basso(args);
  };
  expect_cli_failure(simulate("q.nc", "G21 G90\nG0 Z5\nG1 X10 Q5 F100\n"), 2,
                     dir.file("q.nc") + ":3:8: word 'Q' is not used");
  expect_cli_failure(simulate("arc.nc", "G21 G90\nG0 Z5 X0 Y0\nG1 Z0 F100\nG2 X10 Y0 R2\n"), 2,
                     dir.file("arc.nc") + ":4:");
  expect_cli_failure(simulate("arc.nc", "G21 G90\nG0 Z5 X0 Y0\nG1 Z0 F100\nG2 X10 Y0 R2\n"), 2,
                     "radius");
  expect_cli_failure(simulate("nofeed.nc", "G21 G90\nG1 X1\n"), 2, dir.file("nofeed.nc") + ":2:");
  expect_cli_failure(
      run_basso({"simulate", dir.file("none.nc"), "--tools", kTools, "--tool", "ball3"}), 2,
      dir.file("none.nc"));
}

TEST(SimulateCliErrors, BadOptionsNameTheOption) {
  test::TempDir dir;
  test::write_file(dir.file("ok.nc"), "G21 G90\nG0 Z5\nG0 X1 Y1\nG1 Z-1 F100\nG1 X5\nG0 Z5\nM30\n");
  const std::string ok = dir.file("ok.nc");
  expect_cli_failure(run_basso({"simulate", ok, "--tools", kTools, "--tool", "nosuch"}), 2,
                     "unknown tool 'nosuch'");
  expect_cli_failure(run_basso({"simulate", ok}), 2, "--tool");
  expect_cli_failure(
      run_basso({"simulate", ok, "--tools", kTools, "--tool", "ball3", "--stock-mm", "10x10"}), 2,
      "--stock-mm");
  expect_cli_failure(run_basso({"simulate", ok, "--tools", kTools, "--tool", "ball3", "--error-map",
                                dir.file("e.png")}),
                     2, "needs --target");
  expect_cli_failure(
      run_basso({"simulate", ok, "--tools", kTools, "--tool", "ball3", "--dialect", "fanuc"}), 2,
      "--dialect");
  // One name per dialect, as the writer's; "rs274" (this option's old name) still reads as
  // linuxcnc.
  for (const char* dialect : {"grbl", "linuxcnc", "rs274"}) {
    CliResult r = run_basso(
        {"simulate", ok, "--tools", kTools, "--tool", "ball3", "--dialect", dialect, "--quiet"});
    EXPECT_EQ(r.exit_status, 0) << dialect << ": " << r.output;
  }
  expect_cli_failure(run_basso({"simulate", ok, "--tools", kTools, "--tool", "ball3", "--target",
                                dir.file("none.png")}),
                     2, dir.file("none.png"));
  // The good program itself is fine.
  const CliResult r =
      run_basso({"simulate", ok, "--tools", kTools, "--tool", "ball3", "--stock-mm", "10x10x5"});
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("moves: "), std::string::npos) << r.output;
}

}  // namespace
}  // namespace basso
