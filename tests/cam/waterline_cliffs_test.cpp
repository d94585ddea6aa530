// LoopChecks::clear_of_cliffs tests runs of its quarter-pitch samples at once (the tool dilated by
// half the run more covers each sample's): its answer must be the one the samples give one by one,
// on fields with cliffs and walls where some samples fail and most pass.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../../cam/src/strategy/waterline_repair.h"
#include "basso/cam/cl/gouge_check.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

// The sampled test as written before the runs: every quarter-pitch sample on its own.
bool clear_one_by_one(const detail::LoopChecks& c, const Point3& a, const Point3& b) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  if (c.margin <= 0 || len < 1e-9) return true;
  if (len <= c.pitch)
    return c.points.at(0.5 * (a.x + b.x), 0.5 * (a.y + b.y), c.margin) <=
           0.5 * (a.z + b.z) + detail::kWaterlineGougeTolMm;
  if (c.points.at(0.5 * (a.x + b.x), 0.5 * (a.y + b.y), c.margin + 0.5 * len) <=
      std::min(a.z, b.z) + detail::kWaterlineGougeTolMm)
    return true;
  const int n = std::max(2, static_cast<int>(std::ceil(len / (0.25 * c.pitch))));
  for (int i = 1; i < n; ++i) {
    const double t = static_cast<double>(i) / n;
    if (c.points.at(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), c.margin) >
        a.z + t * (b.z - a.z) + detail::kWaterlineGougeTolMm)
      return false;
  }
  return true;
}

TEST(WaterlineCliffs, RunsOfSamplesGiveTheOneByOneAnswer) {
  for (BorderMode border : {BorderMode::open_air, BorderMode::stock_top}) {
    Heightfield f = test::random_relief(60, 70, 0.1, 21, 3.0);
    std::mt19937 noise_rng(22);
    std::uniform_real_distribution<float> noise(-0.4f, 0.0f);
    for (float& h : f.heights) h += noise(noise_rng);  // pixel noise, as a photograph's
    for (int r = 20; r < 40; ++r)  // a plateau with vertical walls: cliffs for the CL
      for (int c = 25; c < 45; ++c) f.at(r, c) = -0.2f;
    const Tool t = test::make_tool(ToolKind::ball, 2.0);
    const GougeChecker moves(f, t, {.border = border});
    const detail::PointCl points(f, t, {.border = border});
    const detail::LoopChecks check{moves, points, 5e-4, f.pitch_mm};
    std::mt19937 rng(31);
    int passed = 0, failed = 0;
    std::uniform_real_distribution<double> x(-0.5, 7.5), y(-0.5, 6.5), up(0.0, 0.02);
    std::uniform_real_distribution<double> log_len(-3.0, 1.5), angle(0.0, 6.283);
    for (int k = 0; k < 2000; ++k) {
      // Ends a little above the dilated tool's CL (as loop points), moves of every length, from
      // within a cell to a few millimetres: some cross a wall or a cliff between their ends.
      const double ax = x(rng), ay = y(rng), len = std::exp(log_len(rng)), phi = angle(rng);
      const double bx = ax + len * std::cos(phi), by = ay + len * std::sin(phi);
      const Point3 a{ax, ay, points.at(ax, ay, check.margin) + up(rng)};
      const Point3 b{bx, by, points.at(bx, by, check.margin) + up(rng)};
      const bool expected = clear_one_by_one(check, a, b);
      ASSERT_EQ(check.clear_of_cliffs(a, b), expected) << "move " << k;
      (expected ? passed : failed)++;
    }
    EXPECT_GT(passed, 30);  // both answers occur often
    EXPECT_GT(failed, 30);
  }
}

}  // namespace
}  // namespace basso::cam
