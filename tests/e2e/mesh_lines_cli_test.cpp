// End to end: `basso lines MODEL` draws a cube's contours and creases into a PNG and an SVG that
// V-carves; `basso relief MODEL --kind sunken-lines|sunken` writes sunken reliefs (background 0,
// nothing above the stock top); bad options, a view that sees nothing and an empty drawing are
// clear errors (exit 2).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "basso/core/heightmap_io.h"
#include "e2e/cli_process.h"
#include "support/mesh_fixtures.h"
#include "support/temp_dir.h"

namespace basso {
namespace {

using e2e::CliResult;
using e2e::expect_cli_failure;
using e2e::run_basso;

const std::string kTools = BASSO_SOURCE_DIR "/config/tools.json";

TEST(MeshLinesCli, CubeLinesWritePngAndSvgThatVcarve) {
  test::TempDir dir;
  const std::string cube =
      dir.write("cube.stl", test::stl_binary(test::box({0, 0, 0}, {1, 1, 1}))).string();
  const std::string prefix = dir.file("out/cube-lines");
  const CliResult r = run_basso(
      {"lines", cube, "-o", prefix, "--width-mm", "30", "--pitch-mm", "0.1", "--view", "+z"});
  ASSERT_EQ(r.exit_status, 0) << r.output;
  // From +z: the top square's 4 edges are occluding contours (the sides are edge-on), the bottom
  // square's 4 edges and the 4 vertical ones are creases (the vertical ones seen end-on).
  EXPECT_NE(r.output.find("4 contour, 0 boundary, 8 crease, 0 suggestive"), std::string::npos)
      << r.output;
  EXPECT_TRUE(std::filesystem::exists(prefix + ".png"));
  ASSERT_TRUE(std::filesystem::exists(prefix + ".svg"));
  const CliResult v = run_basso({"toolpath", prefix + ".svg", "--strategy", "vcarve", "--tool",
                                 "vbit60", "--tools", kTools, "-o", dir.file("cube.nc")});
  EXPECT_EQ(v.exit_status, 0) << v.output;
}

TEST(MeshLinesCli, SunkenReliefsOfAModelStayAtOrBelowTheStockTop) {
  test::TempDir dir;
  const std::string ball = dir.write("ball.stl", test::stl_binary(test::icosphere(3))).string();
  for (const char* kind : {"sunken-lines", "sunken"}) {
    const std::string prefix = dir.file(std::string("relief-") + kind);
    const CliResult r = run_basso({"relief", ball, "-o", prefix, "--kind", kind, "--width-mm", "30",
                                   "--pitch-mm", "0.2", "--depth-mm", "1.5", "--view", "30,40"});
    ASSERT_EQ(r.exit_status, 0) << r.output;
    auto field = load_heightmap(prefix + ".png");
    ASSERT_TRUE(field) << field.error().to_string();
    const HeightRange range = height_range(*field);
    EXPECT_LE(range.max, 1e-4f) << kind;
    EXPECT_GE(range.min, -1.5f - 1e-3f) << kind;
    EXPECT_LT(range.min, -0.3f) << kind;
  }
}

TEST(MeshLinesCli, BadOptionsAndInputsAreClearErrors) {
  test::TempDir dir;
  const std::string out = dir.file("x");
  const std::string cube =
      dir.write("cube.stl", test::stl_binary(test::box({0, 0, 0}, {1, 1, 1}))).string();
  expect_cli_failure(run_basso({"lines", cube, "-o", out, "--crease-deg", "0"}), 2, "--crease-deg");
  expect_cli_failure(run_basso({"lines", cube, "-o", out, "--view", "up"}), 2, "--view");
  expect_cli_failure(
      run_basso({"lines", cube, "-o", out, "--no-contours", "--no-creases", "--no-suggestive"}), 2,
      "nothing to draw");
  expect_cli_failure(
      run_basso({"relief", cube, "-o", out, "--kind", "sunken-lines", "--depth-mm", "-1"}), 2,
      "--depth-mm");
  Mesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  flat.triangles = {{0, 1, 2}, {0, 2, 3}};
  const std::string square = dir.write("square.stl", test::stl_binary(flat)).string();
  expect_cli_failure(run_basso({"lines", square, "-o", out, "--view", "+x"}), 2, "sees nothing");
  // A sphere has no creases: with the contours off there is nothing to engrave.
  const std::string ball = dir.write("ball.stl", test::stl_binary(test::icosphere(3))).string();
  expect_cli_failure(run_basso({"relief", ball, "-o", out, "--kind", "sunken-lines",
                                "--no-contours", "--no-suggestive"}),
                     2, "line drawing is empty");
  expect_cli_failure(run_basso({"lines", dir.file("missing.stl"), "-o", out}), 2, "missing.stl");
}

}  // namespace
}  // namespace basso
