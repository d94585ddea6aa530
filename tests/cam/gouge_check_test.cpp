// GougeChecker against the dry run's swept envelope: moves along X (raster passes, on a row or
// between rows) and in other directions must give the dry run's deepest cut below the field,
// whatever the move's length, direction, slope and the allowance.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "basso/cam/cl/cl_map.h"
#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/simulate/dry_run.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

using test::make_tool;
using test::random_relief;

// Deepest cut below `field` (+ allowance) of the single feed move a -> b, from the dry run's carved
// Z-map: the stock starts far above the field, so every carved sample is the swept envelope.
double dry_run_gouge_mm(const Heightfield& field, const Tool& tool, const Point3& a,
                        const Point3& b, double stock_to_leave_mm) {
  Toolpath tp;
  Operation op;
  op.tool = tool;
  op.moves.push_back({.kind = MoveKind::feed, .end = b, .feed_mm_per_min = 1000});
  tp.operations.push_back(op);
  DryRunOptions d;
  d.stock.top_z_mm = 50.0;
  d.stock.thickness_mm = 100.0;
  d.start = a;
  d.threads = 1;
  auto report = dry_run(tp, tool, d, &field);
  EXPECT_TRUE(report.has_value()) << report.error().to_string();
  if (!report) return -1;
  double worst = 0.0;
  for (int r = 0; r < field.rows; ++r)
    for (int c = 0; c < field.cols; ++c) {
      const double carved = report->stock.at(r, c) + d.stock.top_z_mm;
      if (carved < d.stock.top_z_mm - 1e-3)
        worst = std::max(worst, field.at(r, c) + stock_to_leave_mm - carved);
    }
  return worst;
}

TEST(GougeChecker, BallAlongXAndOtherMovesMatchTheDryRunsSweptEnvelope) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const Heightfield field = random_relief(40, 70, 0.1, 3);
  int gouging = 0;
  for (const double d : {1.0, 3.0}) {
    for (const ToolKind kind : {ToolKind::ball, ToolKind::vbit}) {
      const Tool tool = make_tool(kind, d);
      for (int trial = 0; trial < 40; ++trial) {
        const double allowance = trial % 4 == 0 ? 0.2 : 0.0;
        const GougeChecker check(field, tool, {.stock_to_leave_mm = allowance});
        // Along X (on a row or between rows) for most trials; any direction for some.
        const double y = field.origin_y_mm +
                         (trial % 3 == 0 ? 10 + 20 * u(rng) : std::round(10 + 20 * u(rng))) * 0.1;
        const double x0 = field.origin_x_mm + 0.5 + 6.0 * u(rng), len = 0.05 + 3.0 * u(rng);
        const double x1 = std::clamp(x0 + (u(rng) < 0.5 ? -len : len), field.origin_x_mm,
                                     field.origin_x_mm + 6.9);
        const double y1 = trial % 5 == 4 ? y + 1.0 * (u(rng) - 0.5) : y;
        const Point3 a{x0, y, -2.5 + 2.5 * u(rng)}, b{x1, y1, -2.5 + 2.5 * u(rng)};
        const double expected = dry_run_gouge_mm(field, tool, a, b, allowance);
        EXPECT_NEAR(check.gouge_mm(a, b), expected, 2e-5)
            << "tool " << tool.name << " trial " << trial;
        gouging += expected > 1e-3;
      }
    }
  }
  EXPECT_GT(gouging, 20);  // the moves were low enough to cut into the field
}

// Between ends at or above the CL (the raster's segments), the fast variant equals the full scan.
TEST(GougeChecker, ClearEndsVariantEqualsTheFullScanOnRasterRows) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0, 1);
  const Heightfield field = random_relief(50, 80, 0.1, 11);
  for (const double d : {1.0, 3.0, 6.0}) {
    const Tool tool = make_tool(ToolKind::ball, d);
    const GougeChecker check(field, tool);
    for (int trial = 0; trial < 30; ++trial) {
      const int row = 5 + static_cast<int>(u(rng) * 40);
      auto cl = cutter_location_row(field, tool, row);
      ASSERT_TRUE(cl.has_value());
      const int c0 = static_cast<int>(u(rng) * 70),
                c1 = std::min(79, c0 + 1 + static_cast<int>(u(rng) * 30));
      const Point3 a{field.x_mm(c0), field.y_mm(row), (*cl)[c0] + 0.01 * u(rng)};
      const Point3 b{field.x_mm(c1), field.y_mm(row), (*cl)[c1] + 0.01 * u(rng)};
      for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, a}})
        EXPECT_NEAR(check.gouge_between_clear_ends_mm(p, q), check.gouge_mm(p, q), 1e-12)
            << "d " << d << " trial " << trial;
    }
  }
}

}  // namespace
}  // namespace basso::cam
