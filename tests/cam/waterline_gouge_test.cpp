// Waterline finishing never gouges, by the exact criterion: every move of the emitted toolpath —
// loops, stay-down links, plunges, rapids — passes GougeChecker::gouge_mm (the cutter swept along
// the move, the dry run's kernel) up to float rounding, on random fields with steep walls for
// ball, flat and V-bit cutters in both border modes. The loops stay closed, simple, at their level
// and on the contour. Regression for issue #3 (a): the emblem's waterline cut 5 mm into the relief
// at its corner — in open air its levels went on below the relief into the empty padding, and
// their loops, interpolated across the cliff at the field's edge, stood inside the cutter's reach.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "../../cam/src/strategy/waterline_repair.h"
#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/strategy/waterline.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

constexpr double kTol = 3e-7;  // float rounding of heights and CL, as the raster tests allow

Tool make_tool(ToolKind kind, double d) {
  Tool t;
  t.name = std::string(to_string(kind));
  t.kind = kind;
  t.diameter_mm = d;
  t.included_angle_deg = 60;
  return t;
}

// A smooth random relief with walls: rectangular plateaus and pits of random height, some of
// them touching the border, so the CL jumps between adjacent samples.
Heightfield walled_relief(int rows, int cols, double pitch, unsigned seed) {
  Heightfield f = test::random_relief(rows, cols, pitch, seed);
  std::mt19937 rng(seed + 1000);
  std::uniform_int_distribution<int> rr(-3, rows - 1), cc(-3, cols - 1), size(2, 12);
  std::uniform_real_distribution<double> level(-3.0, 0.0);
  for (int k = 0; k < 5; ++k) {
    const int r0 = rr(rng), c0 = cc(rng), h = size(rng), w = size(rng);
    const float z = static_cast<float>(level(rng));
    for (int r = std::max(0, r0); r < std::min(rows, r0 + h); ++r)
      for (int c = std::max(0, c0); c < std::min(cols, c0 + w); ++c) f.at(r, c) = z;
  }
  return f;
}

// The largest exact gouge of any move (rapids included) of the operation, and where.
struct Worst {
  double gouge_mm = 0.0;
  std::size_t move = 0;
};
Worst worst_gouge(const GougeChecker& check, const Operation& op, double round_to_mm = 0.0) {
  const auto rounded = [&](Point3 p) {
    if (round_to_mm > 0)
      for (double* v : {&p.x, &p.y, &p.z}) *v = std::round(*v / round_to_mm) * round_to_mm;
    return p;
  };
  Worst w;
  for (std::size_t i = 1; i < op.moves.size(); ++i) {
    const double g = check.gouge_mm(rounded(op.moves[i - 1].end), rounded(op.moves[i].end));
    if (g > w.gouge_mm) w = {g, i};
  }
  return w;
}

// Proper crossing of segments p1p2 and p3p4.
bool cross(const Point3& p1, const Point3& p2, const Point3& p3, const Point3& p4) {
  auto orient = [](const Point3& a, const Point3& b, const Point3& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  };
  const double d1 = orient(p3, p4, p1), d2 = orient(p3, p4, p2);
  const double d3 = orient(p1, p2, p3), d4 = orient(p1, p2, p4);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

// A loop vertex at its level z lying on a grid line is on the contour CL = z within 1 % of the
// pitch: either where the CL, linear between the line's two samples, crosses z (marching
// squares), or on the exact contour — the tool at the vertex cuts nothing and within 1 % of a
// pitch of it the exact CL reaches z (beside a cliff, where the CL jumps past z, the vertex keeps
// a margin of 0.5 % of the pitch at most). Returns false for a point on no grid line (a repair's
// midpoint); such points must still cut nothing.
bool on_contour(const Heightfield& f, const Tool& t, BorderMode border, const test::BruteMap& map,
                const Point3& p, double z, int& on_line) {
  const double tol_mm = 0.01 * f.pitch_mm;
  const double gx = (p.x - f.origin_x_mm) / f.pitch_mm, gy = (p.y - f.origin_y_mm) / f.pitch_mm;
  EXPECT_LE(test::brute_cl(f, t, p.x, p.y, border), z + 1e-5) << p.x << " " << p.y;
  bool on_a_line = false;
  for (bool vertical : {true, false}) {
    if (std::abs((vertical ? gx : gy) - std::round(vertical ? gx : gy)) > 1e-6) continue;
    on_a_line = true;
    double reach = -1e300;  // the highest CL within 1 % of a pitch (16 directions)
    for (int k = 0; k < 16; ++k) {
      const double a = k * std::numbers::pi / 8;
      reach = std::max(reach, test::brute_cl(f, t, p.x + tol_mm * std::cos(a),
                                             p.y + tol_mm * std::sin(a), border));
    }
    if (reach >= z - 1e-5) return ++on_line, true;
    // Linear along the edge of the brute-force map (its origin is shifted by the ring).
    const double mx = (p.x - map.cl.origin_x_mm) / f.pitch_mm,
                 my = (p.y - map.cl.origin_y_mm) / f.pitch_mm;
    const int c = vertical ? static_cast<int>(std::lround(mx)) : static_cast<int>(std::floor(mx));
    const int r = vertical ? static_cast<int>(std::floor(my)) : static_cast<int>(std::lround(my));
    const int r1 = vertical ? r + 1 : r, c1 = vertical ? c : c + 1;
    if (r < 0 || c < 0 || r1 >= map.cl.rows || c1 >= map.cl.cols) continue;
    const double v0 = map.cl.at(r, c), v1 = map.cl.at(r1, c1);
    if ((v0 > z) == (v1 > z)) continue;
    const double along = vertical ? my - r : mx - c;
    if (std::abs((z - v0) / (v1 - v0) - along) <= 0.01) return true;
  }
  on_line += on_a_line;
  return !on_a_line;  // on no grid line (a repair's midpoint): only the no-cut test applies
}

// Every property of the loops of every level.
void expect_good_loops(const Heightfield& f, const Tool& t, const WaterlineOptions& o) {
  auto levels = waterline_levels(f, t, o);
  ASSERT_TRUE(levels) << levels.error().to_string();
  const int ring = static_cast<int>(std::ceil(t.radius_mm() / f.pitch_mm)) + 4;
  const auto map = test::brute_map(f, t, o.border, ring);
  int checked = 0, on_line = 0;
  for (const auto& level : *levels) {
    std::vector<std::pair<Point3, Point3>> segs;
    for (const auto& loop : level.loops) {
      ASSERT_GE(loop.size(), 4u);
      EXPECT_EQ(loop.front(), loop.back());
      for (std::size_t i = 0; i + 1 < loop.size(); ++i) {
        const Point3& p = loop[i];
        EXPECT_GE(p.z, level.z_mm);  // at the level, or lifted by a repair
        if (p.z == level.z_mm) {
          EXPECT_TRUE(on_contour(f, t, o.border, map, p, level.z_mm, on_line))
              << "z " << level.z_mm << " at " << p.x << ", " << p.y << " " << to_string(t.kind)
              << " border " << static_cast<int>(o.border) << " gx "
              << (p.x - f.origin_x_mm) / f.pitch_mm << " gy " << (p.y - f.origin_y_mm) / f.pitch_mm
              << " cl " << test::brute_cl(f, t, p.x, p.y, o.border);
          ++checked;
        }
        segs.push_back({loop[i], loop[i + 1]});
      }
    }
    for (std::size_t i = 0; i < segs.size(); ++i)
      for (std::size_t j = i + 1; j < segs.size(); ++j)
        ASSERT_FALSE(cross(segs[i].first, segs[i].second, segs[j].first, segs[j].second))
            << "z " << level.z_mm << " segments " << i << " and " << j;
  }
  EXPECT_GT(checked, 50) << to_string(t.kind) << " border " << static_cast<int>(o.border);
  // Not vacuous: many are marching-squares vertices (the others are midpoints of segments split
  // round a convex wall or a cliff's rim, pushed off it).
  EXPECT_GT(on_line, 50) << to_string(t.kind) << " border "
                         << static_cast<int>(
                                o.border);  // most loop vertices are marching-squares vertices
}

TEST(WaterlineGouge, PointClIsTheBruteForceClAndTheCheckersStandingGouge) {
  const Heightfield f = walled_relief(30, 34, 0.25, 7);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> ux(f.origin_x_mm - 2.0, f.x_mm(f.cols - 1) + 2.0);
  std::uniform_real_distribution<double> uy(f.origin_y_mm - 2.0, f.y_mm(f.rows - 1) + 2.0);
  std::uniform_real_distribution<double> uz(-3.5, 0.5);
  for (const Tool& t : {make_tool(ToolKind::ball, 2.0), make_tool(ToolKind::flat, 1.5),
                        make_tool(ToolKind::vbit, 3.0)})
    for (BorderMode border : {BorderMode::open_air, BorderMode::stock_top}) {
      const detail::PointCl points(f, t, {.border = border});
      const GougeChecker check(f, t, {.border = border});
      for (int i = 0; i < 300; ++i) {
        const double x = ux(rng), y = uy(rng), z = uz(rng);
        const double exact = points.at(x, y), brute = test::brute_cl(f, t, x, y, border);
        if (std::isinf(brute))
          EXPECT_LT(exact, -1e200);
        else
          EXPECT_NEAR(exact, brute, 1e-6) << x << ", " << y;
        EXPECT_NEAR(std::max(0.0, exact - z), check.gouge_mm({x, y, z}, {x, y, z}), 1e-9);
        // The padded rim only adds material to cut: never lower.
        EXPECT_GE(points.at(x, y, 0.05), exact);
      }
    }
}

TEST(WaterlineGouge, EveryMoveIsGougeFreeOnRandomWalledFields) {
  const Tool tools[] = {make_tool(ToolKind::ball, 2.0), make_tool(ToolKind::flat, 2.0),
                        make_tool(ToolKind::vbit, 3.0)};
  unsigned seed = 11;
  for (const Tool& t : tools)
    for (BorderMode border : {BorderMode::open_air, BorderMode::stock_top}) {
      const Heightfield f = walled_relief(36, 44, 0.25, seed++);
      WaterlineOptions o{.stepdown_mm = 0.45, .border = border, .threads = 2};
      auto op = waterline_finish(f, t, o);
      ASSERT_TRUE(op) << op.error().to_string();
      ASSERT_GT(op->moves.size(), 20u);
      const GougeChecker check(f, t, {.border = border});
      const Worst w = worst_gouge(check, *op);
      EXPECT_LE(w.gouge_mm, kTol) << to_string(t.kind) << " border " << static_cast<int>(border)
                                  << " move " << w.move << " to " << op->moves[w.move].end.x << ", "
                                  << op->moves[w.move].end.y << ", " << op->moves[w.move].end.z;
      expect_good_loops(f, t, o);
    }
}

TEST(WaterlineGouge, ClimbByDefaultAndFeedMovesAtTheLevelsOrLifted) {
  const Heightfield f = walled_relief(30, 30, 0.25, 3);
  const Tool t = make_tool(ToolKind::ball, 2.0);
  auto levels = waterline_levels(f, t, {.stepdown_mm = 0.6});
  ASSERT_TRUE(levels);
  ASSERT_FALSE(levels->empty());
  for (std::size_t k = 0; k < levels->size(); ++k)
    EXPECT_NEAR((*levels)[k].z_mm, -0.6 * static_cast<double>(k + 1), 1e-12);
  // Climb: material (CL > z) on the cutter's right, so a point just right of a segment's middle
  // at the level is higher than the level, one just left is not — on most segments.
  int right_high = 0, total = 0;
  for (const auto& level : *levels)
    for (const auto& loop : level.loops)
      for (std::size_t i = 1; i < loop.size(); ++i) {
        const Point3 &a = loop[i - 1], &b = loop[i];
        const double len = std::hypot(b.x - a.x, b.y - a.y);
        if (a.z != level.z_mm || b.z != level.z_mm || len < 1e-3) continue;
        const double nx = (b.y - a.y) / len, ny = -(b.x - a.x) / len, d = 0.3 * f.pitch_mm;
        const double mx = 0.5 * (a.x + b.x), my = 0.5 * (a.y + b.y);
        const double right = test::brute_cl(f, t, mx + d * nx, my + d * ny, BorderMode::open_air);
        const double left = test::brute_cl(f, t, mx - d * nx, my - d * ny, BorderMode::open_air);
        ++total;
        right_high += right > left;
      }
  ASSERT_GT(total, 50);
  EXPECT_GT(right_high, total * 9 / 10);
}

// Loops that touch the border and go round corners: a field high (0) on its left half, with a
// pillar in one corner and low (-3) elsewhere, so that in open air the loops outside the field
// ride the cliff at its edge (below -R the CL jumps from the relief to nothing within a pitch),
// and in stock-top mode they ride the stock edge (the CL jumps from the stock to the relief).
Heightfield border_field() {
  Heightfield f(40, 50, 0.2, -3.0f);
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < 25; ++c) f.at(r, c) = 0.0f;
  for (int r = 32; r < f.rows; ++r)
    for (int c = 42; c < f.cols; ++c) f.at(r, c) = -0.7f;  // pillar in the top-right corner
  for (int r = 0; r < 6; ++r)
    for (int c = 8; c < 14; ++c) f.at(r, c) = -2.2f;  // notch in the bottom edge of the high half
  return f;
}

TEST(WaterlineGouge, LoopsAtTheBorderAndCornersInBothBorderModes) {
  const Heightfield f = border_field();
  const Tool t = make_tool(ToolKind::ball, 3.0);
  for (BorderMode border : {BorderMode::open_air, BorderMode::stock_top}) {
    const WaterlineOptions o{.stepdown_mm = 0.5, .border = border};
    auto op = waterline_finish(f, t, o);
    ASSERT_TRUE(op) << op.error().to_string();
    const GougeChecker check(f, t, {.border = border});
    const Worst w = worst_gouge(check, *op);
    EXPECT_LE(w.gouge_mm, kTol) << "border " << static_cast<int>(border) << " move " << w.move;
    // Levels stop at the relief's deepest CL (-3): none below it, in open air nor on stock.
    double lowest = 0.0;
    for (const auto& m : op->moves) lowest = std::min(lowest, m.end.z);
    EXPECT_GT(lowest, -3.0);
    // Loops keep a margin off cliffs, so that the G-code's 3 decimals do not put the cutter onto
    // one (a loop vertex at the cliff would cut up to 1.5 mm here); what rounding leaves is its
    // 0.5 um times the slope of a steep but smooth wall.
    const Worst rounded = worst_gouge(check, *op, 1e-3);
    EXPECT_LE(rounded.gouge_mm, 0.02)
        << "border " << static_cast<int>(border) << " move " << rounded.move << " to "
        << op->moves[rounded.move].end.x << ", " << op->moves[rounded.move].end.y << ", "
        << op->moves[rounded.move].end.z;
    expect_good_loops(f, t, o);
  }
}

TEST(WaterlineGouge, ClearingLoopsAreExactlyGougeFree) {
  const Heightfield f = walled_relief(40, 40, 0.25, 21);
  for (const Tool& t : {make_tool(ToolKind::ball, 2.0), make_tool(ToolKind::vbit, 3.0)}) {
    auto op =
        waterline_finish(f, t, {.stepdown_mm = 0.7, .clear_levels = true, .stepover_mm = 0.5});
    ASSERT_TRUE(op) << op.error().to_string();
    const GougeChecker check(f, t);
    const Worst w = worst_gouge(check, *op);
    EXPECT_LE(w.gouge_mm, kTol) << to_string(t.kind) << " move " << w.move;
  }
}

}  // namespace
}  // namespace basso::cam
