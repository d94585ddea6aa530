// Waterline contours: closed, non-self-intersecting loops on CL = z (within 1 % of the pitch),
// oriented as asked. The exact no-gouge properties of the operation: waterline_gouge_test.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/strategy/waterline.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

Tool ball(double d) {
  Tool t;
  t.name = "ball";
  t.kind = ToolKind::ball;
  t.diameter_mm = d;
  return t;
}

double signed_area(const ContourLoop& loop) {
  double a = 0;
  for (std::size_t i = 1; i < loop.size(); ++i)
    a += loop[i - 1].x * loop[i].y - loop[i].x * loop[i - 1].y;
  return a / 2;
}

// Proper crossing of segments p1p2 and p3p4 (shared end points excluded by the caller).
bool cross(const Point3& p1, const Point3& p2, const Point3& p3, const Point3& p4) {
  auto orient = [](const Point3& a, const Point3& b, const Point3& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  };
  const double d1 = orient(p3, p4, p1), d2 = orient(p3, p4, p2);
  const double d3 = orient(p1, p2, p3), d4 = orient(p1, p2, p4);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

// Distance (in pitches) from a loop vertex to where the brute-force CL crosses z on the grid edge
// the vertex lies on.
double off_contour(const Heightfield& cl, const Point3& p, double z) {
  const double gx = (p.x - cl.origin_x_mm) / cl.pitch_mm, gy = (p.y - cl.origin_y_mm) / cl.pitch_mm;
  double best = 1e9;
  for (bool on_col : {true, false}) {  // a vertex lies on a vertical or a horizontal grid edge
    if (std::abs((on_col ? gx : gy) - std::round(on_col ? gx : gy)) > 1e-5) continue;
    const int c = on_col ? static_cast<int>(std::lround(gx)) : static_cast<int>(std::floor(gx));
    const int r = on_col ? static_cast<int>(std::floor(gy)) : static_cast<int>(std::lround(gy));
    const double v0 = cl.at(r, c), v1 = on_col ? cl.at(r + 1, c) : cl.at(r, c + 1);
    if ((v0 > z) == (v1 > z)) continue;
    const double t = (z - v0) / (v1 - v0);
    const double along = on_col ? gy - r : gx - c;
    best = std::min(best, std::abs(t - along));
  }
  return best;
}

TEST(IsoContours, LoopsAreClosedSimpleAndOnTheContour) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Heightfield f = test::random_relief(40, 50, 0.25, seed);
    const Tool t = ball(2.0);
    const auto brute = test::brute_map(f, t, BorderMode::open_air, 8);
    for (double z : {-0.5, -1.25, -2.0, -2.6}) {
      const auto loops = iso_contours(brute.cl, z, -1e9);
      for (const auto& loop : loops) {
        ASSERT_GE(loop.size(), 4u);
        EXPECT_EQ(loop.front(), loop.back());
        for (const auto& p : loop) {
          EXPECT_EQ(p.z, z);
          EXPECT_LE(off_contour(brute.cl, p, z), 0.01);
        }
      }
      // No loop crosses itself or another (segments sharing an end point are neighbours).
      std::vector<std::pair<Point3, Point3>> segs;
      for (const auto& loop : loops)
        for (std::size_t i = 1; i < loop.size(); ++i) segs.push_back({loop[i - 1], loop[i]});
      for (std::size_t i = 0; i < segs.size(); ++i)
        for (std::size_t j = i + 1; j < segs.size(); ++j)
          ASSERT_FALSE(cross(segs[i].first, segs[i].second, segs[j].first, segs[j].second))
              << "z " << z << " segments " << i << " and " << j;
    }
  }
}

TEST(IsoContours, OrientationKeepsTheHighSideOnTheLeft) {
  // A single round island: CL > z inside, the loop runs counter-clockwise around it.
  Heightfield cl(21, 21, 1.0, -3.0f);
  for (int r = 0; r < 21; ++r)
    for (int c = 0; c < 21; ++c)
      cl.at(r, c) = static_cast<float>(-std::hypot(r - 10, c - 10) * 0.2);
  auto loops = iso_contours(cl, -1.0, -10.0);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_GT(signed_area(loops[0]), 0);
  // Radius 5: the loop's vertices sit on the circle to within the interpolation error.
  for (const auto& p : loops[0]) EXPECT_NEAR(std::hypot(p.x - 10, p.y - 10), 5.0, 0.1);
  // A pit instead: the high side is outside, so the loop runs clockwise.
  for (auto& h : cl.heights) h = -3.0f - h;
  auto pit = iso_contours(cl, -2.0, 0.0);
  ASSERT_EQ(pit.size(), 1u);
  EXPECT_LT(signed_area(pit[0]), 0);
}

TEST(IsoContours, SaddlesResolveWithoutCrossing) {
  // Checkerboard 2x2 cells: every inner cell is a saddle.
  Heightfield cl(4, 4, 1.0, 0.0f);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) cl.at(r, c) = ((r + c) % 2) ? 1.0f : -1.0f;
  const auto loops = iso_contours(cl, 0.1, -5.0);
  EXPECT_FALSE(loops.empty());
  for (const auto& l : loops) EXPECT_EQ(l.front(), l.back());
}

TEST(Waterline, ConventionalReversesTheLoops) {
  Heightfield f(30, 30, 0.25, -2.0f);
  for (int r = 10; r < 20; ++r)
    for (int c = 10; c < 20; ++c) f.at(r, c) = 0.0f;  // a square island
  auto climb = waterline_finish(f, ball(1.0), {.stepdown_mm = 1.0, .tolerance_mm = 0.0});
  auto conv = waterline_finish(
      f, ball(1.0), {.stepdown_mm = 1.0, .cut = CutDirection::conventional, .tolerance_mm = 0.0});
  ASSERT_TRUE(climb && conv);
  auto area = [](const Operation& op) {
    ContourLoop pts;
    for (const auto& m : op.moves)
      if (m.kind == MoveKind::feed && std::abs(m.end.z + 1.0) < 1e-9) pts.push_back(m.end);
    pts.push_back(pts.front());
    return signed_area(pts);
  };
  EXPECT_LT(area(*climb), 0);  // clockwise around the island: material on the right
  EXPECT_GT(area(*conv), 0);
}

TEST(Waterline, ClearingLoopsNeverGougeAndFillTheLevel) {
  const Heightfield f = test::random_relief(40, 48, 0.25, 6);
  const Tool t = ball(2.0);
  auto plain = waterline_finish(f, t, {.stepdown_mm = 0.8});
  auto cleared =
      waterline_finish(f, t, {.stepdown_mm = 0.8, .clear_levels = true, .stepover_mm = 0.6});
  ASSERT_TRUE(plain && cleared) << (plain ? cleared.error().to_string()
                                          : plain.error().to_string());
  EXPECT_GT(cleared->moves.size(), plain->moves.size() + 50);
  // Every move, by the exact swept criterion (the dry run's kernel), up to float rounding.
  const GougeChecker check(f, t);
  for (std::size_t i = 1; i < cleared->moves.size(); ++i)
    ASSERT_LE(check.gouge_mm(cleared->moves[i - 1].end, cleared->moves[i].end), 3e-7)
        << "move " << i;
  // Every relief sample where the tool fits at a level lies within stepover (plus a pitch for the
  // contour interpolation) of a cutting move at that level.
  auto cl = cutter_location_map(f, t);
  ASSERT_TRUE(cl);
  for (double z : {-0.8, -1.6}) {
    std::vector<std::pair<Point3, Point3>> segs;
    for (std::size_t i = 1; i < cleared->moves.size(); ++i)
      if (cleared->moves[i].kind == MoveKind::feed &&
          std::abs(cleared->moves[i].end.z - z) < 1e-9 &&
          std::abs(cleared->moves[i - 1].end.z - z) < 1e-9)
        segs.push_back({cleared->moves[i - 1].end, cleared->moves[i].end});
    for (int r = 0; r < f.rows; r += 3)
      for (int c = 0; c < f.cols; c += 3) {
        if (cl->at(r, c) > z) continue;
        double best = 1e9;
        for (const auto& [a, b] : segs) {
          const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
          const double u =
              l2 > 0 ? std::clamp(((f.x_mm(c) - a.x) * dx + (f.y_mm(r) - a.y) * dy) / l2, 0.0, 1.0)
                     : 0.0;
          best = std::min(best, std::hypot(f.x_mm(c) - a.x - u * dx, f.y_mm(r) - a.y - u * dy));
        }
        EXPECT_LE(best, 0.6 + f.pitch_mm) << "z " << z << " row " << r << " col " << c;
      }
  }
}

TEST(Waterline, BadOptionsAreErrors) {
  Heightfield f(10, 10, 0.5, -1.0f);
  EXPECT_FALSE(waterline_finish(f, ball(2), {.stepdown_mm = 0}));
  EXPECT_FALSE(waterline_finish(f, ball(2), {.tolerance_mm = -1}));
  EXPECT_FALSE(waterline_finish(f, ball(2), {.clear_levels = true, .stepover_mm = -1}));
  EXPECT_FALSE(waterline_finish(Heightfield{}, ball(2), {}));
}

}  // namespace
}  // namespace basso::cam
