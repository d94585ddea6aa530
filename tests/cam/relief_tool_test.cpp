// Tool-aware reliefs (issue 12, item 2), checked with the dry run: a relief made for a 3 mm
// ball and carved by that ball spans at least 90 % of the requested depth; which tools have a
// ball tip; which operation of a job is the finishing one.
#include "basso/cam/relief_tool.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "basso/cam/simulate/dry_run.h"
#include "basso/cam/strategy/raster.h"
#include "basso/core/bas_relief.h"
#include "cam/toolpath_checks.h"

namespace basso::cam {
namespace {

// A photo-like picture with what a 3 mm ball cannot follow: thin dark lines 2 samples wide
// every 25 samples, fine ripples, on a dome.
GrayImage lines_on_a_dome(int n) {
  GrayImage image(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double x = (c - n / 2.0) / n, y = (r - n / 2.0) / n;
      double v = 0.5 + 0.3 * std::cos(2.5 * std::hypot(x, y)) +
                 0.03 * std::sin(c * 0.9) * std::sin(r * 0.8);
      if (c % 25 < 2 || r % 25 < 2) v -= 0.35;
      image.at(r, c) = static_cast<float>(std::clamp(v, 0.0, 1.0));
    }
  return image;
}

// (max − min of the carved stock) / depth, carving `relief` with a raster finish of `tool`.
double carved_share(const Heightfield& relief, const Tool& tool, double depth) {
  RasterOptions raster;
  raster.stepover_mm = 0.2;
  auto op = raster_finish(relief, tool, raster);
  EXPECT_TRUE(op) << op.error().to_string();
  Toolpath toolpath;
  toolpath.operations.push_back(std::move(*op));
  DryRunOptions dry;
  dry.stock.thickness_mm = 10.0;
  auto run = dry_run(toolpath, tool, dry, &relief);
  EXPECT_TRUE(run) << run.error().to_string();
  EXPECT_LT(run->target->max_gouge_mm, 1e-3);
  const HeightRange carved = height_range(run->stock);
  return (carved.max - carved.min) / depth;
}

TEST(ReliefTool, ReliefMadeForAThreeMillimetreBallIsCarvedToNinetyPercentOfItsDepth) {
  const Tool ball = test::make_tool(ToolKind::ball, 3.0);
  const GrayImage picture = lines_on_a_dome(200);
  BasReliefOptions plain;
  plain.depth_mm = 3.0;
  plain.pitch_mm = 0.15;
  BasReliefOptions aware = plain;
  aware.tool_radius_mm = *ball_tip_radius_mm(ball);
  auto unaware = make_bas_relief(picture, plain);
  auto shaped = make_bas_relief(picture, aware);
  ASSERT_TRUE(unaware && shaped);
  const HeightRange range = height_range(*shaped);
  EXPECT_EQ(range.max, 0.0f);
  EXPECT_NEAR(range.min, -3.0f, 1e-4);
  const double share_plain = carved_share(*unaware, ball, 3.0);
  const double share_aware = carved_share(*shaped, ball, 3.0);
  RecordProperty("carved_share_plain", std::to_string(share_plain));
  RecordProperty("carved_share_tool_aware", std::to_string(share_aware));
  std::printf("carved share of the depth: plain %.3f, tool-aware %.3f\n", share_plain, share_aware);
  EXPECT_GE(share_aware, 0.90);
  EXPECT_GT(share_aware, share_plain);
}

TEST(ReliefTool, BallTipRadiusByKind) {
  EXPECT_EQ(ball_tip_radius_mm(test::make_tool(ToolKind::ball, 3.0)), 1.5);
  EXPECT_EQ(ball_tip_radius_mm(test::make_tool(ToolKind::tapered_ball, 3.0)), 0.3);
  EXPECT_FALSE(ball_tip_radius_mm(test::make_tool(ToolKind::flat, 3.0)));
  EXPECT_FALSE(ball_tip_radius_mm(test::make_tool(ToolKind::bull, 3.0)));
  EXPECT_FALSE(ball_tip_radius_mm(test::make_tool(ToolKind::vbit, 3.0)));
}

TEST(ReliefTool, FinishingOperationIsTheLastOneThatIsNotRoughing) {
  JobSpec job;
  EXPECT_EQ(finishing_operation(job), nullptr);
  OperationSpec rough, finish, detail;
  rough.strategy = Strategy::rough;
  finish.strategy = Strategy::raster_x;
  finish.name = "finish";
  detail.strategy = Strategy::waterline;
  detail.name = "detail";
  job.operations = {rough};
  EXPECT_EQ(finishing_operation(job), nullptr);
  job.operations = {rough, finish};
  EXPECT_EQ(finishing_operation(job)->name, "finish");
  job.operations = {rough, finish, detail, rough};
  EXPECT_EQ(finishing_operation(job)->name, "detail");
}

}  // namespace
}  // namespace basso::cam
