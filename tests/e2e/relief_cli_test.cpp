// End to end: the built `basso relief` program on real files in a temporary folder — the bundled
// examples become heightmap + sidecar + STL + preview, and every kind of bad input ends with a
// non-zero exit status and a message that names the problem.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "basso/core/heightmap_io.h"
#include "basso/core/image_io.h"
#include "basso/core/stl_export.h"
#include "core/image_files.h"
#include "e2e/cli_process.h"

namespace basso {
namespace {

const std::string kPortrait = BASSO_SOURCE_DIR "/examples/portrait.png";
const std::string kEmblem = BASSO_SOURCE_DIR "/examples/emblem.png";

using CliRun = e2e::CliResult;
// `basso ARGUMENTS` (split at spaces) to its end: exit status and stdout + stderr.
CliRun basso(const std::string& arguments) { return e2e::run_basso_line(arguments); }
constexpr auto expect_failure = e2e::expect_cli_failure;

TEST(ReliefCli, PortraitBecomesHeightmapStlAndPreview) {
  test::TempDir dir;
  const std::string prefix = dir.file("out/portrait");
  const CliRun run =
      basso("relief " + kPortrait + " -o " + prefix +
            " --width-mm 30 --pitch-mm 0.2 --depth-mm 3 --base-mm 1.5 --stl --preview");
  ASSERT_EQ(run.exit_status, 0) << run.output;
  for (const char* suffix : {".png", ".json", ".stl", "-preview.png"})
    EXPECT_NE(run.output.find(prefix + suffix), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("relief 30.00 x 30.00 mm, depth 3.000 mm"), std::string::npos)
      << run.output;

  auto field = load_heightmap(prefix + ".png");
  ASSERT_TRUE(field) << field.error().to_string();
  EXPECT_EQ(field->cols, 151);
  EXPECT_EQ(field->rows, 151);
  EXPECT_NEAR(field->width_mm(), 30.0, 1e-9);
  const HeightRange range = height_range(*field);
  EXPECT_NEAR(range.max, 0.0, 1e-6);
  EXPECT_NEAR(range.min, -3.0, 1e-6);

  const std::string stl = test::read_file(prefix + ".stl");
  ASSERT_EQ(stl.size(), 84 + 50 * stl_triangle_count(field->rows, field->cols));
  float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t pos = 84; pos < stl.size(); pos += 50) {
    float v[12];
    std::memcpy(v, stl.data() + pos, sizeof v);
    for (int k = 3; k < 12; ++k)
      lo[k % 3] = std::min(lo[k % 3], v[k]), hi[k % 3] = std::max(hi[k % 3], v[k]);
  }
  EXPECT_NEAR(hi[0] - lo[0], 30.0, 1e-4);       // width
  EXPECT_NEAR(hi[1] - lo[1], 30.0, 1e-4);       // height
  EXPECT_NEAR(hi[2] - lo[2], 3.0 + 1.5, 1e-4);  // depth + base
  auto preview = load_gray_image(prefix + "-preview.png");
  ASSERT_TRUE(preview) << preview.error().to_string();
  EXPECT_EQ(preview->rows, field->rows);
  EXPECT_EQ(preview->cols, field->cols);
}

TEST(ReliefCli, AlphaBecomesTheHeightmapMaskAndModesRun) {
  test::TempDir dir;
  for (const char* mode : {"gradient", "linear", "depth"}) {
    const std::string prefix = dir.file(std::string("emblem-") + mode);
    std::string command = "relief ";
    command.append(kEmblem).append(" -o ").append(prefix);
    command.append(" --height-mm 20 --pitch-mm 0.25 --mode ").append(mode);
    const CliRun run = basso(command);
    ASSERT_EQ(run.exit_status, 0) << run.output;
    auto field = load_heightmap(prefix + ".png");
    ASSERT_TRUE(field) << field.error().to_string();
    ASSERT_TRUE(field->has_mask()) << mode;
    EXPECT_EQ(field->mask[0], 0) << "the emblem's corner is transparent";
    EXPECT_EQ(field->mask[field->index(field->rows / 2, field->cols / 2)], 1);
    EXPECT_FALSE(std::filesystem::exists(prefix + ".stl")) << "STL only with --stl";
  }
}

TEST(ReliefCli, HelpDescribesTheOptions) {
  const CliRun run = basso("relief --help");
  EXPECT_EQ(run.exit_status, 0);
  for (const char* words :
       {"usage: basso relief INPUT -o OUT_PREFIX", "--width-mm", "--depth-mm", "--stl"})
    EXPECT_NE(run.output.find(words), std::string::npos) << run.output;
  EXPECT_NE(basso("--help").output.find("relief"), std::string::npos);
}

TEST(ReliefCliErrors, BadFilesNameTheFileAndTheProblem) {
  test::TempDir dir;
  const std::string missing = dir.file("missing.png");
  expect_failure(basso("relief " + missing + " -o " + dir.file("o")), 2,
                 missing + ": no such file");

  test::write_file(dir.file("empty.png"), "");
  expect_failure(basso("relief " + dir.file("empty.png") + " -o " + dir.file("o")), 2,
                 dir.file("empty.png") + ": the file is empty");

  test::write_file(dir.file("notes.png"), "shopping list: milk, eggs\n");
  expect_failure(basso("relief " + dir.file("notes.png") + " -o " + dir.file("o")), 2,
                 dir.file("notes.png") + ": not a PNG, JPEG, TIFF or BMP image");

  const std::string png = test::read_file(kPortrait);
  test::write_file(dir.file("cut.png"), png.substr(0, png.size() / 2));
  expect_failure(basso("relief " + dir.file("cut.png") + " -o " + dir.file("o")), 2,
                 dir.file("cut.png") + ": truncated PNG");

  expect_failure(basso("relief " + kPortrait + " -o " + dir.file("o") + " --max-megapixels 0.01"),
                 2, "600 x 600 pixels = 0.36 megapixels is over the limit of 0.01 megapixels");

  expect_failure(basso("relief " + dir.path().string() + " -o " + dir.file("o")), 2,
                 "is a directory");
  EXPECT_FALSE(std::filesystem::exists(dir.file("o.png")));
}

TEST(ReliefCliErrors, BadOptionsNameTheOption) {
  test::TempDir dir;
  const std::string base = "relief " + kPortrait + " -o " + dir.file("o") + " --pitch-mm 0.5 ";
  expect_failure(basso(base + "--width-mm 0"), 2, "--width-mm: must be > 0");
  expect_failure(basso(base + "--width-mm -5"), 2, "--width-mm: must be > 0");
  expect_failure(basso(base + "--depth-mm nan"), 2, "--depth-mm: 'nan' is not a finite number");
  expect_failure(basso(base + "--depth-mm 0"), 2, "--depth-mm");
  expect_failure(basso(base + "--pitch-mm inf"), 2, "--pitch-mm");
  expect_failure(basso(base + "--base-mm 0 --stl"), 2, "--base-mm");
  expect_failure(basso(base + "--sigma-px abc"), 2, "--sigma-px");
  expect_failure(basso(base + "--beta 2"), 2, "--beta");
  expect_failure(basso(base + "--preview --light-elevation-deg 95"), 2, "--light-elevation-deg");
  expect_failure(basso(base + "--mode carve"), 2, "--mode: 'carve' is not a mode");
  expect_failure(basso(base + "--width-mm 10 --height-mm 10"), 2, "not both");
  expect_failure(basso(base + "--colour red"), 2, "unknown option --colour");
  expect_failure(basso("relief " + kPortrait), 2, "-o OUT_PREFIX");
  expect_failure(basso(base + "--tail-percent 30"), 2, "--tail-percent");
  expect_failure(basso(base + "--presmooth-px -1"), 2, "--presmooth-px");
  expect_failure(basso(base + "--presmooth-px 21"), 2,
                 "--presmooth-px: must be in [0, 20] (got 21)");
  expect_failure(basso(base + "--bilateral-sigma-space-px 0"), 2,
                 "--bilateral-sigma-space-px: must be > 0");
  expect_failure(basso(base + "--bilateral-sigma-space-px 51"), 2,
                 "--bilateral-sigma-space-px: must be in (0, 50] (got 51)");
  expect_failure(basso(base + "--bilateral-sigma-gray x"), 2,
                 "--bilateral-sigma-gray: 'x' is not a finite number");
  expect_failure(basso(base + "--noise-floor-factor -1"), 2, "--noise-floor-factor: must be >= 0");
  expect_failure(basso(base + "--noise-floor-factor 101"), 2,
                 "--noise-floor-factor: must be in [0, 100] (got 101)");
  expect_failure(basso(base + "--noise-threshold 0"), 2, "--noise-threshold: must be > 0");
  expect_failure(basso(base + "--base-gain 1.5"), 2, "--base-gain: must be in [0, 1] (got 1.5)");
  expect_failure(basso(base + "--base-sigma-px 2000"), 2,
                 "--base-sigma-px: must be in (0, 1000] (got 2000)");
  const std::string tools = " --tools " BASSO_SOURCE_DIR "/config/tools.json";
  expect_failure(basso(base + "--tool nosuch" + tools), 2, "no tool 'nosuch' in the library");
  expect_failure(basso(base + "--tool flat6" + tools), 2,
                 "needs a ball or tapered-ball finishing tool");
  expect_failure(basso(base + "--tool ball3 --tools " + dir.file("none.json")), 2, "none.json");
  expect_failure(basso(base + "--tools " BASSO_SOURCE_DIR "/config/tools.json"), 2,
                 "--tools only names the library");
  EXPECT_FALSE(std::filesystem::exists(dir.file("o.png")));
}

TEST(ReliefCli, PreSmoothingAndBaseOptionsChangeTheRelief) {
  // Each relief option the CLI offers reaches the relief: the same picture with it differs from
  // the default relief, and still spans exactly the depth.
  test::TempDir dir;
  const std::string base = "relief " + kPortrait + " --width-mm 30 --pitch-mm 0.2 --depth-mm 2 -o ";
  ASSERT_EQ(basso(base + dir.file("plain")).exit_status, 0);
  auto plain = load_heightmap(dir.file("plain.png"));
  ASSERT_TRUE(plain);
  const char* variants[] = {"--no-edge-presmooth",
                            "--bilateral-sigma-space-px 2",
                            "--bilateral-sigma-gray 0.3",
                            "--presmooth-px 2",
                            "--noise-floor-factor 20",
                            "--noise-threshold 0.01",
                            "--boost-weak-gradients",
                            "--base-gain 0.3",
                            "--base-gain 0.3 --base-sigma-px 8"};
  int k = 0;
  for (const char* variant : variants) {
    const std::string out = dir.file("v" + std::to_string(k++));
    const CliRun run = basso(base + out + " " + variant);
    ASSERT_EQ(run.exit_status, 0) << variant << ": " << run.output;
    auto other = load_heightmap(out + ".png");
    ASSERT_TRUE(other) << variant;
    const HeightRange range = height_range(*other);
    EXPECT_NEAR(range.max - range.min, 2.0, 1e-3) << variant;
    double change = 0;
    for (std::size_t i = 0; i < other->size(); ++i)
      change = std::max(change, double(std::fabs(other->heights[i] - plain->heights[i])));
    EXPECT_GT(change, 0.02) << variant << " left the relief as it was";
  }
}

TEST(ReliefCli, ToolAwareReliefForALibraryBall) {
  // --tool ball3 shapes the relief for a 1.5 mm ball: it still spans the depth exactly, and it
  // differs from the plain relief (hollows narrower than the ball are filled).
  test::TempDir dir;
  const std::string base = "relief " + kPortrait + " --width-mm 40 --pitch-mm 0.2 --depth-mm 2 -o ";
  ASSERT_EQ(basso(base + dir.file("plain")).exit_status, 0);
  const CliRun aware = basso(base + dir.file("ball") +
                             " --tool ball3 --tools " BASSO_SOURCE_DIR "/config/tools.json");
  ASSERT_EQ(aware.exit_status, 0) << aware.output;
  auto plain = load_heightmap(dir.file("plain.png"));
  auto ball = load_heightmap(dir.file("ball.png"));
  ASSERT_TRUE(plain && ball);
  const HeightRange range = height_range(*ball);
  EXPECT_NEAR(range.max, 0.0, 1e-3);
  EXPECT_NEAR(range.min, -2.0, 1e-3);
  double filled = 0;
  for (std::size_t i = 0; i < ball->size(); ++i)
    filled = std::max(filled, double(ball->heights[i] - plain->heights[i]));
  EXPECT_GT(filled, 0.05);
}

TEST(ReliefCliErrors, UnwritableOutputIsAnIoFailure) {
  test::TempDir dir;
  test::write_file(dir.file("a-file"), "x");
  expect_failure(
      basso("relief " + kPortrait + " --width-mm 10 --pitch-mm 0.5 -o " + dir.file("a-file/out")),
      3, dir.file("a-file"));
}

}  // namespace
}  // namespace basso
