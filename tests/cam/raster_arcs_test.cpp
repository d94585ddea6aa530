// Arcs in the pass plane (issue #13): raster passes refitted with G2/G3 in G18 (X passes) and G19
// (Y passes). Properties on random noisy profiles: every arc stays within [CL, CL + tolerance] at
// the samples it spans (CL by brute force from the tool profile), and the program is gouge-free by
// the exact swept check of every move, arcs as cut by GRBL (its own chords at arc_tolerance
// 0.002 mm) and as fine chords of the ideal arc; the G-code round-trips, fits GRBL's 80-byte lines
// and GRBL's arc rules (check_grbl).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "basso/cam/arc_geometry.h"
#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/gcode/gcode_writer.h"
#include "basso/cam/gcode/grbl_check.h"
#include "basso/cam/strategy/linking.h"
#include "basso/cam/strategy/raster.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

// Photograph-like: smooth bumps, waves at several scales and per-sample noise (mm).
Heightfield noisy_relief(int rows, int cols, unsigned seed, double noise_mm) {
  Heightfield f = test::random_relief(rows, cols, 0.1, seed, 3.0);
  std::mt19937 rng(seed * 7 + 1);
  std::uniform_real_distribution<double> u(0, 1);
  const double k1 = 0.5 + 2 * u(rng), k2 = 3 + 5 * u(rng), a = 2 * M_PI * u(rng);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double x = f.x_mm(c), y = f.y_mm(r);
      const double w = 0.15 * std::sin(k1 * (std::cos(a) * x + std::sin(a) * y)) +
                       0.03 * std::sin(k2 * x - 0.7 * k2 * y);
      f.at(r, c) =
          static_cast<float>(std::min(0.0, f.at(r, c) + w + noise_mm * (u(rng) - 0.5) - 0.2));
    }
  return f;
}

// Height of the arc move (from `start`) at x (or y for YZ arcs), by bisection on its parameter
// (arcs of a pass are graphs over the pass direction).
double arc_height_at(const Point3& start, const Move& m, double along) {
  const int axis = m.plane == Plane::xz ? 0 : 1;
  const double a0 = coordinate(start, axis), a1 = coordinate(m.end, axis);
  double lo = 0, hi = 1;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double v = coordinate(arc_point(start, m, mid), axis);
    if ((v < along) == (a0 < a1))
      lo = mid;
    else
      hi = mid;
  }
  return arc_point(start, m, 0.5 * (lo + hi)).z;
}

struct Stats {
  int arcs = 0, band_checks = 0;
  double worst_gouge = 0, worst_below = 0, worst_above = 0;
};

Stats check_program(const Operation& op, const Heightfield& f, double tol) {
  Stats s;
  const GougeChecker checker(f, op.tool);
  Point3 at = op.moves.front().end;
  for (std::size_t i = 1; i < op.moves.size(); ++i) {
    const Move& m = op.moves[i];
    if (m.kind == MoveKind::arc_cw || m.kind == MoveKind::arc_ccw) {
      ++s.arcs;
      EXPECT_TRUE(m.plane == Plane::xz || m.plane == Plane::yz);
      // GRBL's own segmentation (mc_arc, arc_tolerance 0.002) and fine chords of the ideal arc.
      const std::size_t n = std::max<std::size_t>(1, grbl_arc_segments(at, m, 0.002));
      Point3 p = at;
      for (std::size_t k = 1; k <= n; ++k) {
        const Point3 q = k == n ? m.end : arc_point(at, m, double(k) / double(n));
        const double g = checker.gouge_mm(p, q);
        if (g > 1e-6 && std::getenv("ARC_DEBUG"))
          std::fprintf(stderr, "arc %zu grbl gouge %g\n", i, g);
        s.worst_gouge = std::max(s.worst_gouge, g);
        p = q;
      }
      p = at;
      for (const Point3& q : arc_chords(at, m, 1e-4)) {
        s.worst_gouge = std::max(s.worst_gouge, checker.gouge_mm(p, q));
        p = q;
      }
      // In the band at every sample strictly inside.
      const bool xz = m.plane == Plane::xz;
      const double a0 = xz ? at.x : at.y, a1 = xz ? m.end.x : m.end.y;
      const double origin = xz ? f.origin_x_mm : f.origin_y_mm;
      const int k0 =
          static_cast<int>(std::floor((std::min(a0, a1) - origin) / f.pitch_mm + 1e-9)) + 1;
      const int k1 =
          static_cast<int>(std::ceil((std::max(a0, a1) - origin) / f.pitch_mm - 1e-9)) - 1;
      for (int k = k0; k <= k1; ++k) {
        const double along = origin + k * f.pitch_mm;
        const double z = arc_height_at(at, m, along);
        const double cl = xz ? test::brute_cl(f, op.tool, along, at.y, BorderMode::open_air)
                             : test::brute_cl(f, op.tool, at.x, along, BorderMode::open_air);
        s.worst_below = std::max(s.worst_below, cl - z);
        s.worst_above = std::max(s.worst_above, z - cl - tol);
        ++s.band_checks;
      }
    } else {
      const double g = checker.gouge_mm(at, m.end);
      if (g > 1e-6 && std::getenv("ARC_DEBUG"))
        std::fprintf(stderr, "line %zu kind %d (%g %g %g)->(%g %g %g) gouge %g\n", i, int(m.kind),
                     at.x, at.y, at.z, m.end.x, m.end.y, m.end.z, g);
      s.worst_gouge = std::max(s.worst_gouge, g);
    }
    at = m.end;
  }
  return s;
}

struct ArcCase {
  RasterAxis axis;
  CutDirection cut;
  double diameter, noise;
};

class RasterArcs : public ::testing::TestWithParam<ArcCase> {};

TEST_P(RasterArcs, InTheBandAndGougeFreeOnRandomProfiles) {
  const ArcCase c = GetParam();
  int arcs = 0;
  for (unsigned seed = 1; seed <= 8;
       ++seed) {  // seed 4, case 3: GRBL's short-arc chords (regression)
    SCOPED_TRACE("seed " + std::to_string(seed));
    Heightfield f = noisy_relief(48, 64, seed, c.noise);
    // Even seeds with the origin on the 1 um grid, odd ones at a random origin.
    if (seed % 2 == 0) f.origin_x_mm = std::round(f.origin_x_mm), f.origin_y_mm = 0.0;
    const Tool tool = test::make_tool(ToolKind::ball, c.diameter);
    // Arcs over two segments and up: many more arcs to test (the default, 3, saves bytes).
    auto op = raster_finish(f, tool,
                            {.axis = c.axis,
                             .cut = c.cut,
                             .stepover_mm = 0.5,
                             .tolerance_mm = 0.01,
                             .arc_min_segments = 2});
    ASSERT_TRUE(op) << op.error().to_string();
    const Stats s = check_program(*op, f, 0.01);
    EXPECT_LE(s.worst_gouge, 1e-6);
    EXPECT_LE(s.worst_below, 1e-6);  // never below the CL at a sample
    EXPECT_LE(s.worst_above, 1e-6);  // never above CL + tolerance
    arcs += s.arcs;
  }
  EXPECT_GT(arcs, 20);  // the property is not vacuous
}

INSTANTIATE_TEST_SUITE_P(
    Profiles, RasterArcs,
    ::testing::Values(ArcCase{RasterAxis::x, CutDirection::zigzag, 3.0, 0.002},
                      ArcCase{RasterAxis::x, CutDirection::climb, 3.0, 0.02},
                      ArcCase{RasterAxis::y, CutDirection::zigzag, 2.0, 0.002},
                      ArcCase{RasterAxis::y, CutDirection::conventional, 1.0, 0.01},
                      ArcCase{RasterAxis::xy, CutDirection::zigzag, 3.0, 0.05}));

TEST(RasterArcs, FewerMovesThanLinesAlone) {
  const Heightfield f = noisy_relief(48, 64, 9, 0.002);
  const Tool tool = test::make_tool(ToolKind::ball, 3.0);
  auto with = raster_finish(f, tool, {.stepover_mm = 0.5});
  auto without = raster_finish(f, tool, {.stepover_mm = 0.5, .arcs = false});
  ASSERT_TRUE(with && without);
  EXPECT_LT(with->moves.size(), without->moves.size());
  for (const Move& m : without->moves)
    EXPECT_TRUE(m.kind == MoveKind::feed || m.kind == MoveKind::rapid);
}

TEST(RasterArcs, GcodeRoundTripsInBothDialects) {
  const Heightfield f = noisy_relief(40, 50, 3, 0.005);
  const Tool tool = test::make_tool(ToolKind::ball, 3.0);
  auto op =
      raster_finish(f, tool, {.axis = RasterAxis::xy, .stepover_mm = 0.5, .arc_min_segments = 2});
  ASSERT_TRUE(op) << op.error().to_string();
  Toolpath tp;
  tp.operations.push_back(*op);
  for (GcodeDialect d : {GcodeDialect::grbl, GcodeDialect::linuxcnc}) {
    SCOPED_TRACE(std::string(to_string(d)));
    auto text = write_gcode(tp, {.dialect = d});
    ASSERT_TRUE(text);
    EXPECT_NE(text->find("G18"), std::string::npos);
    EXPECT_NE(text->find("G19"), std::string::npos);
    std::size_t start = 0;
    while (start < text->size()) {
      const std::size_t end = text->find('\n', start);
      EXPECT_LE(end - start + 1, 80u) << text->substr(start, end - start);
      start = end + 1;
    }
    const ReaderOptions ro{.dialect = d};
    auto back = read_gcode(*text, ro);
    ASSERT_TRUE(back) << back.error().to_string();
    std::vector<Move> in, out;
    for (const Move& m : op->moves) in.push_back(m);
    for (const auto& o : back->operations)
      for (const Move& m : o.moves)
        if (m.kind != MoveKind::dwell) out.push_back(m);
    // The reader's first moves are the writer's climb to safe Z; compare the arcs one by one.
    std::vector<const Move*> arcs_in, arcs_out;
    for (const Move& m : in)
      if (m.kind == MoveKind::arc_cw || m.kind == MoveKind::arc_ccw) arcs_in.push_back(&m);
    for (const Move& m : out)
      if (m.kind == MoveKind::arc_cw || m.kind == MoveKind::arc_ccw) arcs_out.push_back(&m);
    ASSERT_EQ(arcs_in.size(), arcs_out.size());
    ASSERT_GT(arcs_in.size(), 0u);
    for (std::size_t i = 0; i < arcs_in.size(); ++i) {
      EXPECT_EQ(arcs_in[i]->kind, arcs_out[i]->kind);
      EXPECT_EQ(arcs_in[i]->plane, arcs_out[i]->plane);
      EXPECT_NEAR(arcs_in[i]->end.x, arcs_out[i]->end.x, 1e-3);
      EXPECT_NEAR(arcs_in[i]->end.y, arcs_out[i]->end.y, 1e-3);
      EXPECT_NEAR(arcs_in[i]->end.z, arcs_out[i]->end.z, 1e-3);
    }
    if (d == GcodeDialect::grbl) {
      const auto grbl = check_grbl(*text);
      EXPECT_EQ(grbl.rejected, 0u) << (grbl.rejections.empty() ? "" : grbl.rejections[0].message);
    }
  }
}

TEST(RasterArcs, RejectsANegativeChordAllowance) {
  const Heightfield f = noisy_relief(20, 20, 1, 0.0);
  auto op =
      raster_finish(f, test::make_tool(ToolKind::ball, 3.0), {.arc_chord_allowance_mm = -0.001});
  ASSERT_FALSE(op);
  EXPECT_EQ(op.error().code, ErrorCode::invalid_argument);
  EXPECT_NE(op.error().message.find("arc_chord_allowance_mm"), std::string::npos);
}

TEST(RasterArcs, RejectsArcsOverFewerThanTwoSegments) {
  const Heightfield f = noisy_relief(20, 20, 1, 0.0);
  auto op = raster_finish(f, test::make_tool(ToolKind::ball, 3.0), {.arc_min_segments = 1});
  ASSERT_FALSE(op);
  EXPECT_NE(op.error().message.find("arc_min_segments"), std::string::npos);
}

TEST(ReverseSection, KeepsEveryArcAndTurnsItTheOtherWay) {
  Section s;
  s.points = {{0, 0, 0}, {2, 0, 0}, {4, 0, -1}};
  s.arcs = {{.kind = MoveKind::arc_cw, .center = {1, 0, -3}, .plane = Plane::xz}, {}};
  const Move forward{
      .kind = MoveKind::arc_cw, .end = s.points[1], .center = s.arcs[0].center, .plane = Plane::xz};
  const Point3 mid = arc_point(s.points[0], forward, 0.5);
  reverse_section(s);
  ASSERT_EQ(s.arcs.size(), 2u);
  EXPECT_EQ(s.arcs[0].kind, MoveKind::feed);
  EXPECT_EQ(s.arcs[1].kind, MoveKind::arc_ccw);
  const Move back{
      .kind = s.arcs[1].kind, .end = s.points[2], .center = s.arcs[1].center, .plane = Plane::xz};
  const Point3 mid_back = arc_point(s.points[1], back, 0.5);
  EXPECT_NEAR(mid.x, mid_back.x, 1e-12);
  EXPECT_NEAR(mid.z, mid_back.z, 1e-12);
}

}  // namespace
}  // namespace basso::cam
