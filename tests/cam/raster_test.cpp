// Raster finishing: no gouge at any sample a move passes, passes on the CL within the chord
// tolerance, full coverage, pass directions, scallop stepover.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "basso/cam/strategy/raster.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

using test::make_tool;

double segment_distance(double px, double py, const Point3& a, const Point3& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  const double u =
      len2 > 0 ? std::clamp(((px - a.x) * dx + (py - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(px - a.x - u * dx, py - a.y - u * dy);
}

// Largest XY distance from a field sample to the nearest feed move.
double worst_coverage(const Heightfield& f, const Operation& op) {
  double worst = 0;
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.cols; ++c) {
      double best = 1e30;
      for (std::size_t i = 1; i < op.moves.size() && best > 0; ++i)
        if (op.moves[i].kind == MoveKind::feed)
          best = std::min(
              best, segment_distance(f.x_mm(c), f.y_mm(r), op.moves[i - 1].end, op.moves[i].end));
      worst = std::max(worst, best);
    }
  return worst;
}

struct Case {
  ToolKind kind;
  double diameter;
  RasterAxis axis;
  CutDirection cut;
  BorderMode border;
};

TEST(Raster, NoGougeOnTheCLAndFullCoverageForEveryShape) {
  const Case cases[] = {
      {ToolKind::ball, 3.0, RasterAxis::x, CutDirection::zigzag, BorderMode::open_air},
      {ToolKind::ball, 2.0, RasterAxis::y, CutDirection::climb, BorderMode::stock_top},
      {ToolKind::flat, 2.0, RasterAxis::xy, CutDirection::zigzag, BorderMode::open_air},
      {ToolKind::bull, 2.4, RasterAxis::x, CutDirection::conventional, BorderMode::open_air},
      {ToolKind::vbit, 3.0, RasterAxis::y, CutDirection::zigzag, BorderMode::open_air},
      {ToolKind::tapered_ball, 2.5, RasterAxis::xy, CutDirection::climb, BorderMode::stock_top},
  };
  unsigned seed = 1;
  for (const Case& k : cases) {
    SCOPED_TRACE(std::string(to_string(k.kind)) + " " + std::string(to_string(k.axis)));
    const Heightfield f = test::random_relief(41 + static_cast<int>(seed) * 3, 57, 0.2, seed);
    ++seed;
    const Tool t = make_tool(k.kind, k.diameter);
    RasterOptions o;
    o.axis = k.axis;
    o.cut = k.cut;
    o.border = k.border;
    o.stepover_mm = 0.7;
    auto op = raster_finish(f, t, o);
    ASSERT_TRUE(op) << op.error().to_string();
    ASSERT_GT(op->moves.size(), 10u);
    const auto brute = test::brute_map(f, t, k.border);
    EXPECT_GE(test::lowest_clearance(brute.cl, *op), -1e-6);
    // Every cutting move lies within the chord tolerance of the CL at the samples it passes (the
    // passes follow the surface rather than float above it); links may rise higher. A pass that
    // must not gouge a wall between two samples lifts in place over a sample (a vertical move from
    // the CL up), so per sample the lowest point the passes visit there is what must be on the CL.
    std::map<std::pair<long, long>, double> lowest_at_sample;
    for (std::size_t i = 1; i < op->moves.size(); ++i) {
      const auto &a = op->moves[i - 1].end, &b = op->moves[i].end;
      if (op->moves[i].kind != MoveKind::feed || op->moves[i].feed_mm_per_min != t.feed_mm_per_min)
        continue;
      const bool along_x = std::abs(a.y - b.y) < 1e-9, along_y = std::abs(a.x - b.x) < 1e-9;
      const bool vertical = along_x && along_y;
      if (!vertical && !(along_x && !along_y && (k.axis != RasterAxis::y)) &&
          !(along_y && !along_x && k.axis != RasterAxis::x))
        continue;
      const int n = 8;
      for (int s = 0; s <= n; ++s) {
        const double u = static_cast<double>(s) / n;
        const Point3 p{a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), a.z + u * (b.z - a.z)};
        const double cx = (p.x - f.origin_x_mm) / f.pitch_mm,
                     cy = (p.y - f.origin_y_mm) / f.pitch_mm;
        if (std::abs(cx - std::round(cx)) > 1e-6 || std::abs(cy - std::round(cy)) > 1e-6) continue;
        const auto key = std::pair{std::lround(cy), std::lround(cx)};
        auto [it, inserted] = lowest_at_sample.try_emplace(key, p.z);
        if (!inserted) it->second = std::min(it->second, p.z);
      }
    }
    double worst_high = 0;
    for (const auto& [rc, z] : lowest_at_sample)
      worst_high = std::max(
          worst_high, z - brute.cl.at(static_cast<int>(rc.first), static_cast<int>(rc.second)));
    EXPECT_LE(worst_high, o.tolerance_mm + 1e-5);
    EXPECT_LE(worst_coverage(f, *op), o.stepover_mm / 2 + 1e-9);
  }
}

TEST(Raster, OneWayPassesRunOneWay) {
  const Heightfield f = test::random_relief(30, 40, 0.25, 9);
  for (CutDirection cut : {CutDirection::climb, CutDirection::conventional}) {
    for (RasterAxis axis : {RasterAxis::x, RasterAxis::y}) {
      RasterOptions o{.axis = axis, .cut = cut, .stepover_mm = 1.0};
      auto op = raster_finish(f, make_tool(ToolKind::ball, 2), o);
      ASSERT_TRUE(op);
      int forward = 0, backward = 0;
      for (std::size_t i = 1; i < op->moves.size(); ++i) {
        const auto &a = op->moves[i - 1].end, &b = op->moves[i].end;
        if (op->moves[i].kind != MoveKind::feed) continue;
        const double along = axis == RasterAxis::x ? b.x - a.x : b.y - a.y;
        const double across = axis == RasterAxis::x ? b.y - a.y : b.x - a.x;
        if (std::abs(across) > 1e-9) continue;
        if (along > 1e-9) ++forward;
        if (along < -1e-9) ++backward;
      }
      // Climb with an M3 spindle keeps the next (uncut) pass on the cutter's right: X passes
      // stepping +Y run -X; Y passes stepping +X run +Y.
      const bool expect_forward = (axis == RasterAxis::y) == (cut == CutDirection::climb);
      EXPECT_GT(expect_forward ? forward : backward, 0);
      EXPECT_EQ(expect_forward ? backward : forward, 0);
    }
  }
}

TEST(Raster, ZigzagStaysDownBetweenPassesOnAFlatField) {
  Heightfield f(20, 30, 0.5, -1.0f);
  auto op = raster_finish(f, make_tool(ToolKind::ball, 3), {.stepover_mm = 1.0});
  ASSERT_TRUE(op);
  int rapids = 0;
  for (const auto& m : op->moves) rapids += m.kind == MoveKind::rapid;
  // Over to the start at safe Z, down to the approach height, the final retract: no retract between
  // passes. In a flat field each pass is one line: plunge + (pass + link) per pass.
  EXPECT_EQ(rapids, 3);
  EXPECT_LE(op->moves.size(), 3u + 1u + 2u * 20u);
}

TEST(Raster, ScallopStepoverFormula) {
  // Ball: s = 2 sqrt(2 R h - h^2).
  EXPECT_NEAR(stepover_for_scallop_mm(make_tool(ToolKind::ball, 3), 0.01),
              2 * std::sqrt(2 * 1.5 * 0.01 - 1e-4), 1e-12);
  // A 60-degree V-bit: s = 2 h tan(30°).
  EXPECT_NEAR(stepover_for_scallop_mm(make_tool(ToolKind::vbit, 6), 0.1),
              2 * 0.1 * std::tan(M_PI / 6), 1e-12);
  RasterOptions o{.scallop_height_mm = 0.01};
  EXPECT_NEAR(resolved_stepover_mm(make_tool(ToolKind::ball, 3), o), 0.34583, 1e-5);
  Tool t = make_tool(ToolKind::ball, 3);
  t.stepover_mm = 0.5;
  EXPECT_EQ(resolved_stepover_mm(t, {}), 0.5);
  EXPECT_EQ(resolved_stepover_mm(t, {.stepover_mm = 0.2}), 0.2);
}

TEST(Raster, BadOptionsAreErrors) {
  const Heightfield f = test::random_relief(10, 10, 0.2, 3);
  EXPECT_FALSE(raster_finish(f, make_tool(ToolKind::ball, 3), {.stepover_mm = -1}));
  EXPECT_FALSE(raster_finish(f, make_tool(ToolKind::ball, 3), {.tolerance_mm = std::nan("")}));
  EXPECT_FALSE(raster_finish(f, make_tool(ToolKind::ball, -3), {}));
  EXPECT_FALSE(raster_finish(Heightfield{}, make_tool(ToolKind::ball, 3), {}));
}

}  // namespace
}  // namespace basso::cam
