// Z-level roughing: levels, no gouge into the stock to leave, every reachable pass sample cleared,
// entries at plunge feed.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/strategy/roughing.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

Tool flat(double d) {
  Tool t;
  t.name = "flat";
  t.kind = ToolKind::flat;
  t.diameter_mm = d;
  t.feed_mm_per_min = 1800;
  t.plunge_mm_per_min = 400;
  return t;
}

// Stock Z-map after the operation: a flat end mill stamped along every move at quarter-pitch
// steps (the stock starts at the top, z = 0).
Heightfield simulate_flat(const Heightfield& f, const Tool& t, const Operation& op) {
  Heightfield z(f.rows, f.cols, f.pitch_mm, 0.0f);
  z.origin_x_mm = f.origin_x_mm, z.origin_y_mm = f.origin_y_mm;
  const double R = t.radius_mm(), p = f.pitch_mm;
  for (std::size_t i = 1; i < op.moves.size(); ++i) {
    const Point3 a = op.moves[i - 1].end, b = op.moves[i].end;
    const int n =
        std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / (0.25 * p))));
    for (int s = 0; s <= n; ++s) {
      const double u = static_cast<double>(s) / n;
      const double x = a.x + u * (b.x - a.x), y = a.y + u * (b.y - a.y), zz = a.z + u * (b.z - a.z);
      const double cx = (x - f.origin_x_mm) / p, cy = (y - f.origin_y_mm) / p;
      for (int r = static_cast<int>(cy - R / p) - 1; r <= static_cast<int>(cy + R / p) + 1; ++r)
        for (int c = static_cast<int>(cx - R / p) - 1; c <= static_cast<int>(cx + R / p) + 1; ++c) {
          if (r < 0 || c < 0 || r >= f.rows || c >= f.cols) continue;
          if (std::hypot((c - cx) * p, (r - cy) * p) > R) continue;
          z.at(r, c) = std::min(z.at(r, c), static_cast<float>(zz));
        }
    }
  }
  return z;
}

// Deepest gouge (mm) of any move by the exact swept test, into the relief plus `leave`.
double max_gouge_mm(const Heightfield& f, const Tool& t, BorderMode border, double leave,
                    const Operation& op) {
  const GougeChecker check(f, t, {.border = border, .stock_to_leave_mm = leave});
  double worst = 0.0;
  for (std::size_t i = 1; i < op.moves.size(); ++i)
    worst = std::max(worst, check.gouge_mm(op.moves[i - 1].end, op.moves[i].end));
  return worst;
}

TEST(Roughing, LevelsStepDownToTheDeepestCL) {
  EXPECT_EQ(roughing_levels(-2.5, 1.0), (std::vector<double>{-1.0, -2.0, -2.5}));
  EXPECT_EQ(roughing_levels(-2.0, 1.0), (std::vector<double>{-1.0, -2.0}));
  EXPECT_EQ(roughing_levels(-0.4, 1.0), (std::vector<double>{-0.4}));
  EXPECT_TRUE(roughing_levels(0.0, 1.0).empty());
}

TEST(Roughing, NeverCutsIntoTheSkinAndClearsEveryReachableSample) {
  for (RoughEntry entry : {RoughEntry::plunge, RoughEntry::ramp}) {
    for (BorderMode border : {BorderMode::open_air, BorderMode::stock_top}) {
      SCOPED_TRACE(std::string(entry == RoughEntry::ramp ? "ramp" : "plunge") +
                   (border == BorderMode::open_air ? " open air" : " stock top"));
      const Heightfield f = test::random_relief(50, 64, 0.2, 11, 4.0);
      const Tool t = flat(2.0);
      RoughingOptions o{.stepdown_mm = 1.0,
                        .stepover_mm = 0.8,
                        .stock_to_leave_mm = 0.3,
                        .entry = entry,
                        .border = border};
      auto op = rough_z_level(f, t, o);
      ASSERT_TRUE(op) << op.error().to_string();
      // No gouge: by the exact swept test every move, links included, keeps clear of the relief
      // plus the stock to leave (the links are chosen by that test, not by the CL map's samples:
      // beside a flat end mill's cliff the CL interpolated between samples is not the CL).
      EXPECT_LE(max_gouge_mm(f, t, border, 0.3, *op), 1e-6);
      // Independent of any CL: the simulated stock never goes below the relief + skin.
      const Heightfield stock = simulate_flat(f, t, *op);
      double min_skin = 1e9;
      for (std::size_t i = 0; i < f.size(); ++i)
        if (stock.heights[i] < -1e-9)  // cut here
          min_skin = std::min(min_skin, double(stock.heights[i] - f.heights[i]));
      EXPECT_GE(min_skin, 0.3 - 1e-5);
      // Every sample of a pass line where the tool fits at a level is cut down to that level.
      auto cls = cutter_location_map(f, t, {.border = border, .stock_to_leave_mm = 0.3});
      ASSERT_TRUE(cls);
      const auto levels =
          roughing_levels(*std::min_element(cls->heights.begin(), cls->heights.end()), 1.0);
      ASSERT_FALSE(levels.empty());
      const int step = 4;  // 0.8 mm at 0.2 mm pitch
      int checked = 0;
      for (int r = 0; r < f.rows; r += step)
        for (int c = 0; c < f.cols; ++c)
          for (double z : levels)
            if (cls->at(r, c) <= z) {
              EXPECT_LE(stock.at(r, c), z + 1e-5) << "row " << r << " col " << c;
              ++checked;
            }
      EXPECT_GT(checked, 100);
      // Cutting happens at the levels (ramps excepted); between them only lifted links, which
      // climb or run level at feed (descents go at plunge feed, below). Entries and ramps at
      // plunge feed.
      for (std::size_t i = 1; i < op->moves.size(); ++i) {
        const Move& m = op->moves[i];
        if (m.kind != MoveKind::feed || m.feed_mm_per_min != t.feed_mm_per_min) continue;
        const bool at_level = std::any_of(levels.begin(), levels.end(), [&](double l) {
          return std::lround(l * 1e6) == std::lround(m.end.z * 1e6);
        });
        EXPECT_TRUE(at_level || m.end.z >= op->moves[i - 1].end.z - 1e-9) << m.end.z;
      }
      for (std::size_t i = 1; i < op->moves.size(); ++i) {
        if (op->moves[i].kind == MoveKind::feed &&
            op->moves[i].end.z < op->moves[i - 1].end.z - 1e-9) {
          EXPECT_EQ(op->moves[i].feed_mm_per_min, t.plunge_mm_per_min);
        }
      }
    }
  }
}

TEST(Roughing, OffsetLoopsNeverCutIntoTheSkinAndClearEveryReachableSample) {
  const Heightfield f = test::random_relief(44, 56, 0.2, 12, 3.0);
  const Tool t = flat(2.0);
  RoughingOptions o{
      .stepdown_mm = 1.0, .stepover_mm = 0.8, .stock_to_leave_mm = 0.3, .offset_loops = true};
  auto op = rough_z_level(f, t, o);
  ASSERT_TRUE(op) << op.error().to_string();
  const auto cl0 = test::brute_map(f, t, BorderMode::open_air);
  EXPECT_GE(test::lowest_clearance(cl0.cl, *op), 0.3 - 1e-5);
  const Heightfield stock = simulate_flat(f, t, *op);
  auto cls = cutter_location_map(f, t, {.stock_to_leave_mm = 0.3});
  ASSERT_TRUE(cls);
  const auto levels =
      roughing_levels(*std::min_element(cls->heights.begin(), cls->heights.end()), 1.0);
  int checked = 0;
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.cols; ++c) {
      if (stock.at(r, c) < -1e-9) {
        EXPECT_GE(stock.at(r, c) - f.at(r, c), 0.3 - 1e-5);
      }
      for (double z : levels)
        if (cls->at(r, c) <= z) {
          EXPECT_LE(stock.at(r, c), z + 1e-5) << "row " << r << " col " << c << " z " << z;
          ++checked;
        }
    }
  EXPECT_GT(checked, 200);
}

TEST(Roughing, RampEntriesDescendAtTheRampAngle) {
  Heightfield f(20, 60, 0.25, -2.0f);
  RoughingOptions o{.stepdown_mm = 1.0,
                    .stepover_mm = 1.0,
                    .stock_to_leave_mm = 0.0,
                    .entry = RoughEntry::ramp,
                    .ramp_angle_deg = 5.0};
  auto op = rough_z_level(f, flat(3.0), o);
  ASSERT_TRUE(op) << op.error().to_string();
  int ramps = 0;
  for (std::size_t i = 1; i < op->moves.size(); ++i) {
    const auto &a = op->moves[i - 1].end, &b = op->moves[i].end;
    const double run = std::hypot(b.x - a.x, b.y - a.y), drop = a.z - b.z;
    if (op->moves[i].kind != MoveKind::feed || drop <= 1e-9 || run < 1e-9) continue;
    ++ramps;
    EXPECT_LE(drop / run, std::tan(5.0 * M_PI / 180) + 1e-9);
  }
  EXPECT_GT(ramps, 0);
}

TEST(Roughing, BadOptionsAreErrors) {
  Heightfield f(10, 10, 0.5, -1.0f);
  EXPECT_FALSE(rough_z_level(f, flat(2), {.stepdown_mm = 0}));
  EXPECT_FALSE(rough_z_level(f, flat(2), {.stock_to_leave_mm = -1}));
  EXPECT_FALSE(rough_z_level(f, flat(2), {.ramp_angle_deg = 90}));
}

TEST(Roughing, NothingToDoAtTheStockTop) {
  Heightfield f(10, 10, 0.5, 0.0f);
  auto op = rough_z_level(f, flat(2), {});
  ASSERT_TRUE(op);
  EXPECT_TRUE(op->moves.empty());
}

}  // namespace
}  // namespace basso::cam
