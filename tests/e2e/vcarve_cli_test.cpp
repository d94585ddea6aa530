// End to end: `basso toolpath SIGN.svg --strategy vcarve` writes G-code whose deepest cut is the
// outline's half-width / tan(θ/2); an open outline, a non-V tool and an SVG for another strategy
// end with exit status 2 and a message naming the problem.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "e2e/cli_process.h"
#include "support/temp_dir.h"

namespace basso {
namespace {

using e2e::CliResult;
using e2e::expect_cli_failure;
using e2e::run_basso;

const std::string kTools = BASSO_SOURCE_DIR "/config/tools.json";

std::string write_svg(const test::TempDir& dir, const std::string& name, const std::string& d) {
  const std::string path = dir.file(name);
  std::ofstream(path) << "<svg xmlns=\"http://www.w3.org/2000/svg\">\n  <path d=\"" << d
                      << "\"/>\n</svg>\n";
  return path;
}

double deepest_z(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  double z = 0;
  while (std::getline(in, line))
    if (auto at = line.find('Z'); at != std::string::npos)
      z = std::min(z, std::stod(line.substr(at + 1)));
  return z;
}

TEST(VcarveCli, SvgOutlineBecomesGcodeCutToTheCentreline) {
  test::TempDir dir;
  // A 30 x 10 mm plate with a 6 mm hole: the centreline between the long edges is 5 mm from both.
  const std::string svg =
      write_svg(dir, "sign.svg", "M0 0 H30 V10 H0 Z M18 5 a3 3 0 1 0 6 0 a3 3 0 1 0 -6 0 z");
  const std::string out = dir.file("sign.nc");
  const CliResult r = run_basso({"toolpath", svg, "--strategy", "vcarve", "--tool", "vbit90",
                                 "--tools", kTools, "-o", out, "--stock-thickness-mm", "10"});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("vcarve"), std::string::npos) << r.output;
  // vbit90 is 12.7 mm wide: r_max 6.35 mm > 5 mm, so the deepest point is 5 / tan(45°).
  EXPECT_NEAR(deepest_z(out), -5.0, 0.002);
}

TEST(VcarveCli, BadOutlinesAndToolsAreClearErrors) {
  test::TempDir dir;
  const std::string open = write_svg(dir, "open.svg", "M0 0 H30 V10 H0");
  const std::string closed = write_svg(dir, "closed.svg", "M0 0 H30 V10 H0 Z");
  const std::string out = dir.file("x.nc");
  expect_cli_failure(run_basso({"toolpath", open, "--strategy", "vcarve", "--tool", "vbit60",
                                "--tools", kTools, "-o", out}),
                     2, "is open: V-carving needs closed outlines");
  expect_cli_failure(run_basso({"toolpath", closed, "--strategy", "vcarve", "--tool", "ball3",
                                "--tools", kTools, "-o", out}),
                     2, "vcarve needs a V-bit");
  expect_cli_failure(
      run_basso({"toolpath", closed, "--strategy", "raster-x", "--tools", kTools, "-o", out}), 2,
      "an SVG outline is for --strategy vcarve");
  expect_cli_failure(
      run_basso({"toolpath", closed, "--strategy", "vcarve", "--tool", "vbit60", "--tools", kTools,
                 "--max-depth-mm", "1", "--clearing-tool", "ball3", "-o", out}),
      2, "clearing_tool must be a flat end mill");
}

}  // namespace
}  // namespace basso
