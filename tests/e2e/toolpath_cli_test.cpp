// End to end: the built `basso toolpath` program on a relief that `basso relief` made from a
// bundled example, in a temporary folder — G-code for GRBL and LinuxCNC (the latter read back by
// LinuxCNC's own `rs274` interpreter), a multi-operation job spec, the daemon's job document as
// a spec, and bad input that ends with exit status 2 and a message naming the problem.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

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

// A 30 x 30 mm, 3 mm deep relief of the portrait at 0.2 mm pitch: DIR/relief.png + .json.
std::string make_relief(const test::TempDir& dir) {
  const std::string prefix = dir.file("tmp/relief");
  const CliResult r = run_basso({"relief", kPortrait, "-o", prefix, "--width-mm", "30",
                                 "--pitch-mm", "0.2", "--depth-mm", "3"});
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_TRUE(fs::exists(prefix + ".json")) << r.output;
  return prefix + ".png";
}

int count_lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

bool ends_with_line(const std::string& text, const std::string& line) {
  return text.size() > line.size() && text.ends_with(line + "\n") &&
         text[text.size() - line.size() - 2] == '\n';
}

TEST(ToolpathCli, ReliefBecomesGrblGcodeWithASummary) {
  test::TempDir dir;
  const std::string relief = make_relief(dir);
  const std::string out = dir.file("out.nc");
  const CliResult r = run_basso({"toolpath", relief, "--tools", kTools, "--tool", "ball3.175",
                                 "--strategy", "raster-x", "-o", out});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  ASSERT_TRUE(fs::exists(out));
  const std::string gcode = test::read_file(out);
  EXPECT_TRUE(gcode.starts_with("G21 G90 G17 G94\n")) << gcode.substr(0, 80);
  EXPECT_TRUE(ends_with_line(gcode, "M30")) << gcode.substr(gcode.size() - 40);
  EXPECT_NE(gcode.find("M3 S20000"), std::string::npos)
      << "the library's spindle speed for ball3.175";
  // The summary reports the file's true size and line count.
  EXPECT_NE(r.output.find(out + ": 1 operation, "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("G-code " + std::to_string(gcode.size()) + " bytes, " +
                          std::to_string(count_lines(gcode)) + " lines (grbl)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("1. raster-x ball3.175 (T1 ball3.175)"), std::string::npos) << r.output;
}

TEST(ToolpathCli, LinuxcncOutputPassesRs274) {
  test::TempDir dir;
  const std::string relief = make_relief(dir);
  const std::string out = dir.file("out.ngc");
  const CliResult r =
      run_basso({"toolpath", relief, "--tools", kTools, "--tool", "ball3", "--strategy", "raster-y",
                 "--stepover-mm", "0.6", "--dialect", "linuxcnc", "--quiet", "-o", out});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_TRUE(r.output.empty()) << "--quiet: " << r.output;
  const std::string gcode = test::read_file(out);
  EXPECT_TRUE(gcode.starts_with("G21 G90 G17 G94 G64 P0.01\n")) << gcode.substr(0, 80);

  std::string rs274;
  for (const char* folder : {"/usr/bin", "/usr/local/bin", "/bin"})
    if (fs::exists(fs::path(folder) / "rs274")) rs274 = (fs::path(folder) / "rs274").string();
  ASSERT_FALSE(rs274.empty()) << "LinuxCNC's rs274 is missing: run scripts/deps.sh";
  test::write_file(dir.file("tool.tbl"), "T1 P1 D3 Z0 ;ball\n");
  const std::string log = dir.file("rs274.txt");
  const int status = std::system(
      (rs274 + " -t " + dir.file("tool.tbl") + " -g " + out + " < /dev/null > " + log + " 2>&1")
          .c_str());
  const std::string canon = test::read_file(log);
  EXPECT_EQ(status, 0) << canon.substr(canon.size() > 2000 ? canon.size() - 2000 : 0);
  EXPECT_EQ(canon.find("Cannot"), std::string::npos);
  EXPECT_NE(canon.find("PROGRAM_END"), std::string::npos);
  EXPECT_NE(canon.find("STRAIGHT_FEED("), std::string::npos);
}

TEST(ToolpathCli, JobSpecWithTwoOperations) {
  test::TempDir dir;
  const std::string relief = make_relief(dir);
  // The shape of docs/job-spec.md's full example, cut down to two operations.
  test::write_file(dir.file("job.json"), R"({
    "stock": {"width_mm": 40, "height_mm": 40, "thickness_mm": 10},
    "relief": {"x_mm": 5, "y_mm": 5},
    "dialect": "grbl",
    "comments": true,
    "operations": [
      {"name": "rough", "strategy": "rough", "tool": "flat3.175", "stepdown_mm": 1, "stock_to_leave_mm": 0.3},
      {"name": "finish", "strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 0.8}
    ]
  })");
  const std::string out = dir.file("job.nc");
  const CliResult r =
      run_basso({"toolpath", relief, "--tools", kTools, "--spec", dir.file("job.json"), "-o", out});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find(out + ": 2 operations"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1. rough (T1 flat3.175)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2. finish (T2 ball3.175)"), std::string::npos) << r.output;
  const std::string gcode = test::read_file(out);
  EXPECT_NE(gcode.find("(rough: flat3.175)"), std::string::npos);
  EXPECT_NE(gcode.find("(finish: ball3.175)"), std::string::npos);
  EXPECT_NE(gcode.find("\nM0\n"), std::string::npos) << "GRBL: a pause for the tool change";
  EXPECT_TRUE(ends_with_line(gcode, "M30"));

  // The flags of a single operation do not mix with a spec.
  expect_cli_failure(run_basso({"toolpath", relief, "--tools", kTools, "--spec",
                                dir.file("job.json"), "--tool", "ball3", "-o", out}),
                     2, "is for jobs without --spec");
}

// The daemon's job document (examples/emblem-job.json: machine, name, bas_relief around the
// toolpath spec) works with --spec: the same G-code as its toolpath part alone, with a note on
// stderr naming the keys set aside; wrong types of those keys are still errors.
TEST(ToolpathCli, SpecMayBeTheDaemonsJobDocument) {
  test::TempDir dir;
  const std::string relief = make_relief(dir);
  const std::string doc = BASSO_SOURCE_DIR "/examples/emblem-job.json";
  CliResult r =
      run_basso({"toolpath", relief, "--tools", kTools, "--spec", doc, "-o", dir.file("doc.nc")});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("note: " + doc +
                          " is a bassod job document; using its toolpath spec and setting aside "
                          "machine, name, bas_relief"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("1. finish (T1 ball3.175)"), std::string::npos) << r.output;
  // The toolpath part of the same document, by hand.
  test::write_file(dir.file("plain.json"), R"({
    "stock": {"width_mm": 70, "height_mm": 70, "thickness_mm": 12},
    "relief": {"x_mm": 5, "y_mm": 5},
    "operations": [{"name": "finish", "strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 0.8}]
  })");
  r = run_basso({"toolpath", relief, "--tools", kTools, "--spec", dir.file("plain.json"), "-o",
                 dir.file("plain.nc")});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(r.output.find("note:"), std::string::npos) << "a plain spec gets no note: " << r.output;
  const std::string gcode = test::read_file(dir.file("doc.nc"));
  EXPECT_GT(gcode.size(), 1000u);
  EXPECT_EQ(gcode, test::read_file(dir.file("plain.nc")));
  // --quiet is quiet about it too.
  r = run_basso(
      {"toolpath", relief, "--tools", kTools, "--spec", doc, "--quiet", "-o", dir.file("q.nc")});
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_TRUE(r.output.empty()) << r.output;

  // The daemon keys are checked as bassod checks them.
  const std::string ops = R"("operations": [{"strategy": "raster-x", "tool": "ball3"}])";
  const std::pair<std::string, std::string> bad[] = {
      {R"("machine": 7)", "machine: must be a string"},
      {R"("name": ["x"])", "name: must be a string"},
      {R"("dry_run": "yes")", "dry_run: must be true or false"},
      {R"("input_kind": "photo")", "input_kind: must be image, heightmap, gcode or mesh"},
      {R"("input_kind": "gcode")", "input_kind: is gcode: that job streams a ready program"},
      {R"("bas_relief": {"gamma": "high"})", "bas_relief.gamma: must be a number"},
      {R"("bas_relief": {"colour": 1})", "bas_relief.colour: unknown relief option"},
  };
  for (const auto& [key, words] : bad) {
    test::write_file(dir.file("bad.json"), "{" + key + ", " + ops + "}");
    expect_cli_failure(run_basso({"toolpath", relief, "--tools", kTools, "--spec",
                                  dir.file("bad.json"), "-o", dir.file("bad.nc")}),
                       2, dir.file("bad.json") + ": " + words);
  }
  // And the toolpath part is still the cam spec, with its own errors.
  test::write_file(dir.file("typo.json"), R"({"machine": "router1", "stok": {}, )" + ops + "}");
  expect_cli_failure(run_basso({"toolpath", relief, "--tools", kTools, "--spec",
                                dir.file("typo.json"), "-o", dir.file("bad.nc")}),
                     2, "stok is not a known field");
  EXPECT_FALSE(fs::exists(dir.file("bad.nc")));
}

TEST(ToolpathCliErrors, BadOptionsNameTheProblem) {
  test::TempDir dir;
  const std::string relief = make_relief(dir);
  const std::string out = dir.file("bad.nc");
  auto toolpath = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"toolpath", relief, "--tools", kTools, "-o", out};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_basso(args);
  };
  expect_cli_failure(toolpath({"--tool", "nosuch"}), 2, "tool 'nosuch' is not in the tool library");
  expect_cli_failure(toolpath({"--stepover-mm", "0"}), 2, "stepover_mm must be > 0");
  expect_cli_failure(toolpath({"--stepover-mm", "abc"}), 2, "--stepover-mm");
  expect_cli_failure(toolpath({"--strategy", "nonsense"}), 2, "strategy 'nonsense' is not one of");
  expect_cli_failure(toolpath({"--dialect", "fanuc"}), 2, "fanuc");
  expect_cli_failure(toolpath({"--origin", "middle"}), 2, "--origin");
  expect_cli_failure(toolpath({"--boundary", "part"}), 2, "operations[0].boundary");
  expect_cli_failure(toolpath({"--strategy", "rough", "--boundary", "relief"}), 2,
                     "raster strategies only");
  expect_cli_failure(run_basso({"toolpath", relief, "--tools", kTools}), 2, "-o OUT.nc");
  expect_cli_failure(run_basso({"toolpath", relief, "--tools", dir.file("none.json"), "-o", out}),
                     2, dir.file("none.json"));
  EXPECT_FALSE(fs::exists(out)) << "nothing is written on bad input";
}

TEST(ToolpathCliErrors, BadFilesNameTheFile) {
  test::TempDir dir;
  const std::string relief = make_relief(dir);
  const std::string out = dir.file("bad.nc");
  const std::string missing = dir.file("missing.png");
  expect_cli_failure(run_basso({"toolpath", missing, "--tools", kTools, "-o", out}), 2,
                     missing + ": no such file");

  test::write_file(dir.file("broken.json"), R"({"operations": [)");
  expect_cli_failure(run_basso({"toolpath", relief, "--tools", kTools, "--spec",
                                dir.file("broken.json"), "-o", out}),
                     2, dir.file("broken.json") + ": job spec is not valid JSON");
  test::write_file(dir.file("typo.json"),
                   R"({"operations": [{"strategy": "raster-x", "tool": "ball3"}], "stok": {}})");
  expect_cli_failure(run_basso({"toolpath", relief, "--tools", kTools, "--spec",
                                dir.file("typo.json"), "-o", out}),
                     2, "stok is not a known field");
  expect_cli_failure(run_basso({"toolpath", relief, "--tools", kTools, "--spec",
                                dir.file("none.json"), "-o", out}),
                     2, dir.file("none.json"));
  EXPECT_FALSE(fs::exists(out));

  // An unwritable output is an I/O failure, exit 3.
  test::write_file(dir.file("a-file"), "x");
  expect_cli_failure(
      run_basso({"toolpath", relief, "--tools", kTools, "-o", dir.file("a-file/out.nc")}), 3,
      dir.file("a-file/out.nc"));
}

}  // namespace
}  // namespace basso
