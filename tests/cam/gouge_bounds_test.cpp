// GougeChecker's pruning bounds (the lowest-end bound per block, the parabola bound of a ball
// along X per sample, block and 4-row tile; gouge_check.h) against brute force: the swept kernel
// (SegmentSweep) at every lattice point around the move. On smooth, photograph-like and plane
// fields, balls of several radii, moves along X on a row and between rows at and below the CL,
// level and steep, with and without an allowance, under both border modes, the checker's gouge is
// the brute-force maximum and its gouging samples are the brute-force ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <utility>

#include "basso/cam/cl/cl_map.h"
#include "basso/cam/cl/gouge_check.h"
#include "simulate/swept_cutter.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

using test::make_tool;
using test::random_relief;

struct Brute {
  double gouge = 0.0;
  std::set<std::pair<int, int>> gouging;  // samples cut deeper than 1e-9 mm
};

// Every lattice point within the cutter's reach of the move plus a margin, inside the field or
// (stock_top) outside it at z = 0, through the kernel.
Brute brute_force(const Heightfield& f, const Tool& tool, const GougeCheckOptions& o,
                  const Point3& a, const Point3& b) {
  const detail::CutterShape shape(tool);
  const detail::SegmentSweep sweep(shape, a, b);
  const int reach = static_cast<int>(shape.radius / f.pitch_mm) + 3;
  const int c0 = static_cast<int>((std::min(a.x, b.x) - f.origin_x_mm) / f.pitch_mm) - reach;
  const int c1 = static_cast<int>((std::max(a.x, b.x) - f.origin_x_mm) / f.pitch_mm) + reach;
  const int r0 = static_cast<int>((std::min(a.y, b.y) - f.origin_y_mm) / f.pitch_mm) - reach;
  const int r1 = static_cast<int>((std::max(a.y, b.y) - f.origin_y_mm) / f.pitch_mm) + reach;
  Brute out;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c) {
      const bool in = r >= 0 && r < f.rows && c >= 0 && c < f.cols;
      if (!in && o.border != BorderMode::stock_top) continue;
      const double fq = (in ? f.at(r, c) : 0.0) + o.stock_to_leave_mm;
      const double qx = f.x_mm(c), qy = f.y_mm(r);
      const double z = sweep.height(sweep.along(qx, qy), sweep.across(qx, qy));
      if (z < fq) out.gouge = std::max(out.gouge, fq - z);
      if (z < fq - 1e-9) out.gouging.insert({r, c});
    }
  return out;
}

TEST(GougeBounds, BallAlongXMatchesBruteForce) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0, 1);
  int gouging_moves = 0, clear_moves = 0;
  for (const int surface : {0, 1, 2}) {  // smooth, noisy, a tilted plane (the bounds are tight)
    const bool noisy = surface == 1;
    Heightfield f = random_relief(60, 90, 0.1, noisy ? 4 : 9);
    if (noisy)
      for (float& h : f.heights) h = static_cast<float>(std::min(0.0, h - 0.3 * u(rng)));
    if (surface == 2)
      for (int r = 0; r < f.rows; ++r)
        for (int c = 0; c < f.cols; ++c)
          f.at(r, c) = static_cast<float>(-4.0 + 0.35 * f.x_mm(c) - 0.1 * f.y_mm(r));
    for (const double d : {1.0, 3.0, 6.0}) {
      const Tool tool = make_tool(ToolKind::ball, d);
      for (int trial = 0; trial < 60; ++trial) {
        const GougeCheckOptions o{
            .border = trial % 2 == 0 ? BorderMode::open_air : BorderMode::stock_top,
            .stock_to_leave_mm = trial % 3 == 0 ? 0.15 : 0.0};
        const GougeChecker check(f, tool, o);
        // On a row (the raster's case) or between rows; near the field's edge now and then.
        const int row = static_cast<int>(u(rng) * (f.rows - 1));
        const double y = f.y_mm(row) + (trial % 4 == 3 ? 0.05 * u(rng) : 0.0);
        const int ca = static_cast<int>(u(rng) * (f.cols - 1));
        const int cb = std::clamp(ca + static_cast<int>((u(rng) - 0.5) * 40), 0, f.cols - 1);
        if (ca == cb) continue;
        auto cl = cutter_location_row(
            f, tool, row, {.border = o.border, .stock_to_leave_mm = o.stock_to_leave_mm});
        ASSERT_TRUE(cl);
        // At the CL plus up to 0.02 mm (mostly clear), up to 0.02 or 0.3 mm below it (gouging), or
        // steep (one end lifted by up to 3 mm).
        const double below = trial % 5 == 1 ? (trial % 2 == 0 ? 0.3 : 0.02) * u(rng) : 0.0;
        const double steep = trial % 5 == 2 ? 3.0 * u(rng) : 0.0;
        const Point3 a{f.x_mm(ca), y, (*cl)[ca] + 0.02 * u(rng) - below + steep};
        const Point3 b{f.x_mm(cb), y, (*cl)[cb] + 0.02 * u(rng) - below};
        const Brute expected = brute_force(f, tool, o, a, b);
        EXPECT_NEAR(check.gouge_mm(a, b), expected.gouge, 1e-12) << "d " << d << " " << trial;
        std::set<std::pair<int, int>> got;
        for (const auto& q : check.gouging_samples(a, b))
          if (expected.gouging.count({q.row, q.col}) > 0) got.insert({q.row, q.col});
        EXPECT_EQ(got, expected.gouging) << "d " << d << " trial " << trial;
        (expected.gouge > 1e-6 ? gouging_moves : clear_moves) += 1;
      }
    }
  }
  EXPECT_GT(gouging_moves, 30);  // both kinds of move were tried
  EXPECT_GT(clear_moves, 30);
}

// From a gouge-free start (at or above the CL at a lattice point) to any end, in any direction,
// steep, vertical, below the CL: the one-sided window gives the full scan's gouge.
TEST(GougeBounds, ClearStartVariantEqualsTheFullScan) {
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(0, 1);
  Heightfield f = random_relief(50, 80, 0.1, 13);
  for (float& h : f.heights) h = static_cast<float>(std::min(0.0, h - 0.2 * u(rng)));
  int gouging = 0;
  for (const ToolKind kind : {ToolKind::ball, ToolKind::flat, ToolKind::vbit, ToolKind::bull}) {
    const Tool tool = make_tool(kind, 3.0);
    for (int trial = 0; trial < 50; ++trial) {
      const GougeCheckOptions o{
          .border = trial % 2 == 0 ? BorderMode::open_air : BorderMode::stock_top,
          .stock_to_leave_mm = trial % 3 == 0 ? 0.1 : 0.0};
      const GougeChecker check(f, tool, o);
      const int row = 3 + static_cast<int>(u(rng) * 44), col = 3 + static_cast<int>(u(rng) * 74);
      auto cl = cutter_location_row(f, tool, row,
                                    {.border = o.border, .stock_to_leave_mm = o.stock_to_leave_mm});
      ASSERT_TRUE(cl);
      const Point3 a{f.x_mm(col), f.y_mm(row), (*cl)[col] + 0.01 * u(rng)};
      // Along X (the arcs' check chords), any direction, or straight down.
      const double len = 0.05 + 2.0 * u(rng), dir = u(rng) < 0.5 ? -1.0 : 1.0;
      Point3 b{a.x + dir * len, a.y, a.z + 1.5 * (u(rng) - 0.6)};
      if (trial % 4 == 1) b.y += 1.5 * (u(rng) - 0.5);
      if (trial % 7 == 3) b = {a.x, a.y, a.z - 0.5 * u(rng)};
      const double full = check.gouge_mm(a, b);
      EXPECT_NEAR(check.gouge_from_clear_start_mm(a, b), full, 1e-7)
          << "tool " << tool.name << " trial " << trial;
      gouging += full > 1e-3;
    }
  }
  EXPECT_GT(gouging, 40);
  // A spike just beyond a low end: only the tool standing at the end reaches it, so a window
  // bounded on the end's side too would miss it.
  Heightfield flat(30, 60, 0.1, -1.0f);
  flat.at(15, 43) = 0.0f;
  const GougeChecker spike(flat, make_tool(ToolKind::ball, 3.0));
  const Point3 a{flat.x_mm(20), flat.y_mm(15), -0.9}, b{flat.x_mm(40), flat.y_mm(15), -1.2};
  EXPECT_NEAR(spike.gouge_mm(a, b),
              brute_force(flat, make_tool(ToolKind::ball, 3.0), {}, a, b).gouge, 1e-12);
  EXPECT_GT(spike.gouge_mm(a, b), 1.0);
  EXPECT_NEAR(spike.gouge_from_clear_start_mm(a, b), spike.gouge_mm(a, b), 1e-9);
}

}  // namespace
}  // namespace basso::cam
