// Split pass corners (issue #13, machine time): raster passes whose sharp corners are replaced by
// short chamfers (strategy/pass_corners.h). Properties on random noisy profiles: the program is
// gouge-free by the exact swept check of every move (arcs as GRBL's own chords and as fine chords),
// never below the CL at a sample, its mean deviation from the brute-force CL within the tolerance;
// the planner (GRBL model, grbl-defaults) plans it faster than the same passes unsplit; the G-code
// fits GRBL's rules. Bad options are rejected by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "basso/cam/arc_geometry.h"
#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/gcode/gcode_writer.h"
#include "basso/cam/gcode/grbl_check.h"
#include "basso/cam/job_spec.h"
#include "basso/cam/simulate/run_time_planner.h"
#include "basso/cam/strategy/raster.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

// Photograph-like: a random relief with per-sample noise of `noise_mm` (peak to peak).
Heightfield noisy(int rows, int cols, unsigned seed, double noise_mm) {
  Heightfield f = test::random_relief(rows, cols, 0.1, seed, 3.0);
  std::mt19937 rng(seed * 13 + 5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (float& h : f.heights) h = static_cast<float>(std::min(0.0, h - 0.2 + noise_mm * u(rng)));
  return f;
}

struct Quality {
  double worst_gouge = 0, worst_below = 0, deviation_sum = 0;
  int samples = 0, moves = 0;
};

// Every move by the exact swept check; every straight cutting move at the samples it spans
// against the brute-force CL (below it: a gouge at a sample; above: the deviation).
Quality quality(const Operation& op, const Heightfield& f) {
  Quality q;
  const GougeChecker check(f, op.tool);
  Point3 at = op.moves.front().end;
  for (std::size_t i = 1; i < op.moves.size(); ++i) {
    const Move& m = op.moves[i];
    ++q.moves;
    if (m.kind == MoveKind::arc_cw || m.kind == MoveKind::arc_ccw) {
      Point3 p = at;
      const std::size_t n = std::max<std::size_t>(1, grbl_arc_segments(at, m, 0.002));
      for (std::size_t k = 1; k <= n; ++k) {
        const Point3 e = k == n ? m.end : arc_point(at, m, double(k) / double(n));
        q.worst_gouge = std::max(q.worst_gouge, check.gouge_mm(p, e));
        p = e;
      }
      p = at;
      for (const Point3& e : arc_chords(at, m, 1e-4))
        q.worst_gouge = std::max(q.worst_gouge, check.gouge_mm(p, e)), p = e;
    } else {
      q.worst_gouge = std::max(q.worst_gouge, check.gouge_mm(at, m.end));
      const bool cutting = m.kind == MoveKind::feed && at.z < 0 && m.end.z < 0;
      const bool along_x = std::abs(m.end.y - at.y) < 1e-9 && std::abs(m.end.x - at.x) > 1e-9;
      const bool along_y = std::abs(m.end.x - at.x) < 1e-9 && std::abs(m.end.y - at.y) > 1e-9;
      if (cutting && (along_x || along_y)) {
        const double a0 = along_x ? at.x : at.y, a1 = along_x ? m.end.x : m.end.y;
        const double origin = along_x ? f.origin_x_mm : f.origin_y_mm;
        const int k0 =
            static_cast<int>(std::floor((std::min(a0, a1) - origin) / f.pitch_mm + 1e-9)) + 1;
        const int k1 =
            static_cast<int>(std::ceil((std::max(a0, a1) - origin) / f.pitch_mm - 1e-9)) - 1;
        for (int k = k0; k <= k1; ++k) {
          const double s = origin + k * f.pitch_mm, t = (s - a0) / (a1 - a0);
          const double z = at.z + t * (m.end.z - at.z);
          const double cl = along_x ? test::brute_cl(f, op.tool, s, at.y, BorderMode::open_air)
                                    : test::brute_cl(f, op.tool, at.x, s, BorderMode::open_air);
          q.worst_below = std::max(q.worst_below, cl - z);
          q.deviation_sum += std::abs(z - cl), ++q.samples;
        }
      }
    }
    at = m.end;
  }
  return q;
}

struct CornerCase {
  RasterAxis axis;
  bool arcs;
  double diameter, noise;
};

class RasterCorners : public ::testing::TestWithParam<CornerCase> {};

TEST_P(RasterCorners, GougeFreeInTheBandAndFasterOnRandomProfiles) {
  const CornerCase c = GetParam();
  const Tool tool = test::make_tool(ToolKind::ball, c.diameter);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Heightfield f = noisy(40, 56, seed, c.noise);
    RasterOptions o{.axis = c.axis, .stepover_mm = 0.5, .tolerance_mm = 0.01, .arcs = c.arcs};
    auto sharp = raster_finish(f, tool, o);
    o.corner_split_rad = 0.15;
    auto split = raster_finish(f, tool, o);
    ASSERT_TRUE(sharp && split) << (sharp ? split.error() : sharp.error()).to_string();
    const Quality q = quality(*split, f);
    EXPECT_LE(q.worst_gouge, 1e-6);
    EXPECT_LE(q.worst_below, 1e-6);
    ASSERT_GT(q.samples, 100);
    // Mean deviation: within the tolerance where the surface allows it (heavy noise makes the
    // unsplit passes lift over walls too), and never more than 0.5 um above the unsplit passes'.
    const Quality base = quality(*sharp, f);
    const double mean = q.deviation_sum / q.samples;
    const double base_mean = base.deviation_sum / base.samples;
    std::fprintf(stderr, "mean deviation %.5f (unsplit %.5f) mm\n", mean, base_mean);
    EXPECT_LE(mean, base_mean + 5e-4);
    if (c.noise <= 0.02) {
      EXPECT_LE(mean, 0.01);
    }
    EXPECT_GT(split->moves.size(), sharp->moves.size());  // corners were split: not vacuous
    Toolpath a, b;
    a.operations.push_back(*sharp), b.operations.push_back(*split);
    auto ta = estimate_run_time(a, MachineProfile{}), tb = estimate_run_time(b, MachineProfile{});
    ASSERT_TRUE(ta && tb);
    EXPECT_LT(tb->planned_s, ta->planned_s);
  }
}

INSTANTIATE_TEST_SUITE_P(Profiles, RasterCorners,
                         ::testing::Values(CornerCase{RasterAxis::x, false, 3.0, 0.05},
                                           CornerCase{RasterAxis::x, true, 3.0, 0.02},
                                           CornerCase{RasterAxis::y, true, 2.0, 0.1},
                                           CornerCase{RasterAxis::xy, true, 1.0, 0.05}));

// Corner splitting replaces the arc refit (an arc's end corners cannot be split; on photographs the
// all-line split passes plan faster, docs/performance.md "Session 8"): with corner_split_rad > 0
// the moves are those of arcs = false, whatever `arcs` says, and contain no arc.
TEST(RasterCorners, SplittingCornersReplacesTheArcRefit) {
  const Tool tool = test::make_tool(ToolKind::ball, 3.0);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Heightfield f = noisy(40, 56, seed, 0.02);
    RasterOptions o{.axis = RasterAxis::xy, .stepover_mm = 0.5, .tolerance_mm = 0.01};
    auto arcs = raster_finish(f, tool, o);  // not vacuous: the unsplit passes do have arcs
    ASSERT_TRUE(arcs) << arcs.error().to_string();
    EXPECT_TRUE(std::any_of(arcs->moves.begin(), arcs->moves.end(), [](const Move& m) {
      return m.kind == MoveKind::arc_cw || m.kind == MoveKind::arc_ccw;
    }));
    o.corner_split_rad = 0.15;
    auto with = raster_finish(f, tool, o);
    o.arcs = false;
    auto without = raster_finish(f, tool, o);
    ASSERT_TRUE(with && without);
    ASSERT_EQ(with->moves.size(), without->moves.size());
    for (std::size_t i = 0; i < with->moves.size(); ++i) {
      const Move &a = with->moves[i], &b = without->moves[i];
      EXPECT_TRUE(a.kind == b.kind && a.end.x == b.end.x && a.end.y == b.end.y &&
                  a.end.z == b.end.z)
          << "move " << i;
      EXPECT_NE(a.kind, MoveKind::arc_cw);
      EXPECT_NE(a.kind, MoveKind::arc_ccw);
    }
  }
}

// The chamfer points are written at 0.1 um (Move::fine; at 1 um their short segments' directions
// turn by up to 0.05 rad, and the planner reads them from the text), the other points at 1 um.
// The program read back from its text, in both dialects, is the verified one: zero gouge by the
// exact swept check of every move, never below the brute-force CL at a sample.
TEST(RasterCorners, ProgramReadBackFromItsTextIsGougeFree) {
  const Tool tool = test::make_tool(ToolKind::ball, 3.0);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    // The lattice on the 1 um grid, as a picture's is (origin 0, pitch 0.1): the writer rounds
    // the other points' X and Y to 1 um, which moves them off an off-grid lattice's lines.
    Heightfield f = noisy(40, 56, seed, 0.05);
    f.origin_x_mm = f.origin_y_mm = 0.0;
    auto op = raster_finish(f, tool,
                            {.axis = RasterAxis::xy, .stepover_mm = 0.5, .corner_split_rad = 0.15});
    ASSERT_TRUE(op) << op.error().to_string();
    const auto fine =
        std::count_if(op->moves.begin(), op->moves.end(), [](const Move& m) { return m.fine; });
    EXPECT_GT(fine, 10);  // not vacuous: chamfers were made, and only they are fine
    EXPECT_LT(fine, static_cast<std::ptrdiff_t>(op->moves.size()));
    for (GcodeDialect dialect : {GcodeDialect::grbl, GcodeDialect::linuxcnc}) {
      Toolpath tp;
      tp.operations.push_back(*op);
      auto text = write_gcode(tp, {.dialect = dialect});
      ASSERT_TRUE(text) << text.error().to_string();
      ReaderOptions reader;
      reader.dialect = dialect;
      auto back = read_gcode(*text, reader);
      ASSERT_TRUE(back) << back.error().to_string();
      Operation read;
      read.tool = tool;
      for (const auto& o : back->operations)
        read.moves.insert(read.moves.end(), o.moves.begin(), o.moves.end());
      ASSERT_GT(read.moves.size(), 2u);
      const Quality q = quality(read, f);
      EXPECT_LE(q.worst_gouge, 1e-6);
      EXPECT_LE(q.worst_below, 1e-6);
      EXPECT_GT(q.samples, 100);
    }
  }
}

TEST(RasterCorners, GcodeKeepsGrblsRules) {
  const Heightfield f = noisy(40, 50, 7, 0.05);
  auto op = raster_finish(f, test::make_tool(ToolKind::ball, 3.0),
                          {.axis = RasterAxis::xy, .stepover_mm = 0.5, .corner_split_rad = 0.1});
  ASSERT_TRUE(op) << op.error().to_string();
  Toolpath tp;
  tp.operations.push_back(*op);
  auto text = write_gcode(tp, {.dialect = GcodeDialect::grbl});
  ASSERT_TRUE(text);
  const auto grbl = check_grbl(*text);
  EXPECT_EQ(grbl.rejected, 0u) << (grbl.rejections.empty() ? "" : grbl.rejections[0].message);
}

TEST(RasterCorners, RejectsATurnOutOfRange) {
  const Heightfield f = noisy(20, 20, 1, 0.0);
  for (double bad : {-0.1, 3.2, std::nan("")}) {
    auto op = raster_finish(f, test::make_tool(ToolKind::ball, 3.0), {.corner_split_rad = bad});
    ASSERT_FALSE(op);
    EXPECT_EQ(op.error().code, ErrorCode::invalid_argument);
    EXPECT_NE(op.error().message.find("corner_split_rad"), std::string::npos);
  }
}

TEST(RasterCorners, JobSpecRejectsABadTurnAndOtherStrategies) {
  ToolLibrary lib;
  lib.tools.push_back(test::make_tool(ToolKind::ball, 3.0));
  lib.tools.back().name = "ball3";
  auto ok = parse_job_spec(
      R"({"operations": [{"strategy": "raster-x", "tool": "ball3", "corner_split_rad": 0.15}]})",
      lib, "job.json");
  ASSERT_TRUE(ok) << ok.error().to_string();
  EXPECT_DOUBLE_EQ(ok->operations[0].corner_split_rad, 0.15);
  auto negative = parse_job_spec(
      R"({"operations": [{"strategy": "raster-x", "tool": "ball3", "corner_split_rad": -1}]})", lib,
      "job.json");
  ASSERT_FALSE(negative);
  EXPECT_NE(negative.error().to_string().find("operations[0].corner_split_rad"), std::string::npos)
      << negative.error().to_string();
  auto waterline = parse_job_spec(
      R"({"operations": [{"strategy": "waterline", "tool": "ball3", "corner_split_rad": 0.2}]})",
      lib, "job.json");
  ASSERT_FALSE(waterline);
  EXPECT_NE(waterline.error().to_string().find("raster strategies only"), std::string::npos);
}

}  // namespace
}  // namespace basso::cam
