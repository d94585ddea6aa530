// Raster finishing never gouges, by the exact criterion: the dry run carves the stock with the
// cutter's swept envelope along every move (not only its positions at the samples) and compares
// with the target relief. Regression for issue #3: straight moves between CL points 0.1 mm apart
// across a steep wall cut into the wall (1.95 mm on the emblem relief).
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/simulate/dry_run.h"
#include "basso/cam/strategy/raster.h"
#include "basso/core/heightmap_io.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

using test::make_tool;

// Dry run of one raster of `field` against `field` itself: the deepest gouge, mm.
double raster_gouge_mm(const Heightfield& field, const Tool& tool, RasterAxis axis,
                       double stepover_mm) {
  RasterOptions o;
  o.axis = axis;
  o.stepover_mm = stepover_mm;
  o.threads = 2;
  auto op = raster_finish(field, tool, o);
  EXPECT_TRUE(op.has_value());
  if (!op) return 1e9;
  Toolpath tp;
  tp.operations.push_back(*op);
  DryRunOptions d;
  d.stock.thickness_mm = 20;
  d.start = {field.origin_x_mm, field.origin_y_mm, o.safe_z_mm};
  d.threads = 2;
  auto report = dry_run(tp, tool, d, &field);
  EXPECT_TRUE(report.has_value());
  if (!report || !report->target) return 1e9;
  // The dry run must also have carved something: a finishing pass leaves the relief reachable.
  EXPECT_GT(report->removed_volume_mm3, 0.0);
  return report->target->max_gouge_mm;
}

TEST(RasterGouge, SteepWallBetweenAdjacentSamplesAndThinPostAreNotCutInto) {
  Heightfield f(60, 80, 0.1, -5.0f);
  for (int r = 0; r < f.rows; ++r)
    for (int c = 40; c < f.cols; ++c) f.at(r, c) = -2.0f;  // 3 mm step between columns 39 and 40
  for (int r = 28; r <= 30; ++r)
    for (int c = 15; c <= 16; ++c) f.at(r, c) = -0.5f;  // tall thin post, 0.2 x 0.3 mm
  const Tool ball = make_tool(ToolKind::ball, 3.0);
  // The straight move across the wall, from the CL at one sample to the CL at the next, gouges;
  // the repaired raster does not.
  EXPECT_GT(segment_gouge_mm(f, ball, {f.x_mm(38), 1.0, -5.0}, {f.x_mm(39), 1.0, -2.5}), 0.1);
  for (RasterAxis axis : {RasterAxis::x, RasterAxis::y})
    EXPECT_LE(raster_gouge_mm(f, ball, axis, 0.3), 1e-6) << to_string(axis);
}

// A field of random plateaus and steep steps (every sample a jump of up to `jump` mm).
Heightfield random_steps(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Heightfield f(rows, cols, 0.1, -3.0f);
  f.origin_x_mm = 3.0 * u(rng);
  f.origin_y_mm = -2.0 * u(rng);
  for (int k = 0; k < 14; ++k) {  // random boxes at random heights
    const int r0 = static_cast<int>(u(rng) * rows), c0 = static_cast<int>(u(rng) * cols);
    const int h = 1 + static_cast<int>(u(rng) * rows / 3),
              w = 1 + static_cast<int>(u(rng) * cols / 3);
    const float z = static_cast<float>(-3.0 * u(rng));
    for (int r = r0; r < std::min(rows, r0 + h); ++r)
      for (int c = c0; c < std::min(cols, c0 + w); ++c) f.at(r, c) = z;
  }
  for (int k = 0; k < 6; ++k)  // single-sample spikes
    f.at(static_cast<int>(u(rng) * rows), static_cast<int>(u(rng) * cols)) =
        static_cast<float>(-u(rng));
  return f;
}

TEST(RasterGouge, RandomSteppedFieldsForBallFlatAndVBitAlongXAndY) {
  const Tool tools[] = {make_tool(ToolKind::ball, 2.0), make_tool(ToolKind::flat, 1.5),
                        make_tool(ToolKind::vbit, 3.0)};
  unsigned seed = 11;
  for (const Tool& tool : tools)
    for (RasterAxis axis : {RasterAxis::x, RasterAxis::y}) {
      const Heightfield f = random_steps(40, 50, seed++);
      EXPECT_LE(raster_gouge_mm(f, tool, axis, 0.4), 1e-6) << tool.name << " " << to_string(axis);
    }
}

TEST(RasterGouge, BundledEmblemReliefHasNoGouge) {
  DepthImageOptions o;
  o.depth_mm = 3.0;
  o.pitch_mm = 0.2;
  auto full = load_depth_image(std::string(BASSO_SOURCE_DIR) + "/examples/emblem.png", o);
  ASSERT_TRUE(full.has_value()) << full.error().message;
  // 200 x 200 samples: every second pixel, keeping the steep silhouette of the emblem.
  Heightfield f(full->rows / 2, full->cols / 2, 0.4);
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.cols; ++c) f.at(r, c) = full->at(2 * r, 2 * c);
  const Tool ball = make_tool(ToolKind::ball, 3.175);
  EXPECT_LE(raster_gouge_mm(f, ball, RasterAxis::x, 0.8), 1e-6);
}

TEST(RasterGouge, GougeCheckAgreesWithTheSweptEnvelopeBruteForce) {
  const Heightfield f = random_steps(30, 30, 99);
  const Tool tools[] = {make_tool(ToolKind::ball, 2.0), make_tool(ToolKind::vbit, 2.0)};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(f.origin_x_mm - 0.5, f.x_mm(f.cols - 1) + 0.5);
  std::uniform_real_distribution<double> y(f.origin_y_mm - 0.5, f.y_mm(f.rows - 1) + 0.5);
  std::uniform_real_distribution<double> z(-3.5, 0.5);
  for (const Tool& tool : tools)
    for (int i = 0; i < 40; ++i) {
      const Point3 a{x(rng), y(rng), z(rng)}, b{x(rng), y(rng), z(rng)};
      double brute = 0;
      for (int r = 0; r < f.rows; ++r)
        for (int c = 0; c < f.cols; ++c)
          brute =
              std::max(brute, f.at(r, c) - swept_cutter_height(tool, a, b, f.x_mm(c), f.y_mm(r)));
      EXPECT_NEAR(segment_gouge_mm(f, tool, a, b), brute, 1e-9) << tool.name << " move " << i;
    }
}

// The fast path for moves between clear positions (on the CL at lattice samples, along X as the
// raster's passes are) finds the same gouge as the full scan.
TEST(RasterGouge, ClearEndsFastPathAgreesWithFullScan) {
  const Heightfield f = random_steps(30, 40, 7);
  const Tool tools[] = {make_tool(ToolKind::ball, 2.0), make_tool(ToolKind::vbit, 2.0),
                        make_tool(ToolKind::flat, 1.0)};
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> row(0, f.rows - 1), col(0, f.cols - 1), len(-6, 6);
  for (const Tool& tool : tools) {
    auto cl = cutter_location_map(f, tool);
    ASSERT_TRUE(cl.has_value());
    const GougeChecker check(f, tool);
    int gouging = 0;
    for (int i = 0; i < 200; ++i) {
      const int r = row(rng), c = col(rng), c2 = std::clamp(c + len(rng), 0, f.cols - 1);
      const Point3 a{f.x_mm(c), f.y_mm(r), cl->at(r, c)}, b{f.x_mm(c2), f.y_mm(r), cl->at(r, c2)};
      const double full = check.gouge_mm(a, b);
      gouging += full > 1e-6;
      // (1e-7: the ends are on the float CL, clear only up to its rounding.)
      EXPECT_NEAR(check.gouge_between_clear_ends_mm(a, b), full, 1e-7)
          << tool.name << " move " << i;
    }
    EXPECT_GT(gouging, 0) << tool.name;  // the straight CL-to-CL moves do gouge on steps
  }
}

}  // namespace
}  // namespace basso::cam
