// End to end: `basso lines` writes a PNG and an SVG whose closed outlines V-carve with `basso
// toolpath`; `basso relief --kind sunken-lines` and `--kind sunken --mode depth` write heightmaps
// with the background exactly at 0 and nothing above it; bad kinds, a sunken relief of a picture
// without --mode depth and a model without triangles are clear errors (exit 2), and so is a line
// drawing without basso's OpenCV module.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "basso/core/heightmap_io.h"
#include "e2e/cli_process.h"
#include "support/temp_dir.h"

namespace basso {
namespace {

using e2e::CliResult;
using e2e::expect_cli_failure;
using e2e::run_basso;

const std::string kPortrait = BASSO_SOURCE_DIR "/examples/portrait.png";
const std::string kEmblem = BASSO_SOURCE_DIR "/examples/emblem.png";
const std::string kTools = BASSO_SOURCE_DIR "/config/tools.json";

TEST(SunkenCli, LinesWritePngAndSvgThatVcarve) {
  test::TempDir dir;
  const std::string prefix = dir.file("out/portrait-lines");
  const CliResult r = run_basso({"lines", kPortrait, "-o", prefix, "--min-area-px", "60"});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(prefix + ".png"));
  std::ifstream svg(prefix + ".svg");
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<path"), std::string::npos);
  EXPECT_NE(text.find('Z'), std::string::npos);
  EXPECT_NE(r.output.find("closed outlines"), std::string::npos) << r.output;
  // The outlines are closed and simple: they V-carve as they are.
  const CliResult v = run_basso({"toolpath", prefix + ".svg", "--strategy", "vcarve", "--tool",
                                 "vbit60", "--tools", kTools, "-o", dir.file("lines.nc")});
  EXPECT_EQ(v.exit_status, 0) << v.output;
}

TEST(SunkenCli, SunkenLinesAndSmoothSunkenReliefsStayAtOrBelowTheStockTop) {
  test::TempDir dir;
  for (const std::vector<std::string>& kind :
       {std::vector<std::string>{"--kind", "sunken-lines"},
        std::vector<std::string>{"--kind", "sunken", "--mode", "depth"}}) {
    const std::string prefix = dir.file("relief-" + kind[1]);
    std::vector<std::string> args{"relief", kEmblem,      "-o",  prefix,       "--width-mm",
                                  "40",     "--pitch-mm", "0.2", "--depth-mm", "2"};
    args.insert(args.end(), kind.begin(), kind.end());
    const CliResult r = run_basso(args);
    ASSERT_EQ(r.exit_status, 0) << r.output;
    auto field = load_heightmap(prefix + ".png");
    ASSERT_TRUE(field) << field.error().to_string();
    const HeightRange range = height_range(*field);
    EXPECT_LE(range.max, 1e-4f) << kind[1];
    EXPECT_GE(range.min, -2.0f - 1e-3f) << kind[1];
    EXPECT_LT(range.min, -0.5f) << kind[1];
  }
}

TEST(SunkenCli, BadKindsAndInputsAreClearErrors) {
  test::TempDir dir;
  const std::string out = dir.file("x");
  expect_cli_failure(run_basso({"relief", kEmblem, "-o", out, "--kind", "engraved"}), 2,
                     "is not a relief kind");
  expect_cli_failure(run_basso({"relief", kEmblem, "-o", out, "--kind", "sunken"}), 2,
                     "--mode depth");
  const std::string stl = dir.file("model.stl");
  std::ofstream(stl) << "solid x\nendsolid x\n";
  expect_cli_failure(run_basso({"lines", stl, "-o", out}), 2, "model.stl");
  expect_cli_failure(run_basso({"lines", kEmblem, "-o", out, "--erode-px", "4"}), 2, "erode");
  expect_cli_failure(run_basso({"lines", kEmblem, "-o", out, "--detector", "sobel"}), 2,
                     "xdog or canny");
}

// OpenCV is a module loaded on first use (core/src/opencv_kernels.h): without it a line drawing is
// a clear error naming the module, and everything that draws no lines still works.
TEST(SunkenCli, WithoutTheOpenCvModuleLineDrawingsFailClearlyAndOtherReliefsWork) {
  test::TempDir dir;
  const std::string missing = dir.file("no-such-module.so");
  ::setenv("BASSO_OPENCV_MODULE", missing.c_str(), 1);
  const CliResult lines = run_basso({"lines", kPortrait, "-o", dir.file("lines")});
  const CliResult relief = run_basso({"relief", kPortrait, "-o", dir.file("relief")});
  ::unsetenv("BASSO_OPENCV_MODULE");
  expect_cli_failure(lines, 2, "OpenCV module");
  EXPECT_NE(lines.output.find(missing), std::string::npos) << lines.output;
  EXPECT_EQ(relief.exit_status, 0) << relief.output;
  EXPECT_TRUE(std::filesystem::exists(dir.file("relief.png")));
}

}  // namespace
}  // namespace basso
