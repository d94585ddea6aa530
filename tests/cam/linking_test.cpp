// Links between sections: stay down when the straight link is gouge-free, else a lifted link
// (up, across, down) at the least height the exact check allows, else a retract to safe Z.
#include <gtest/gtest.h>

#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/strategy/linking.h"
#include "basso/cam/strategy/raster.h"
#include "basso/cam/toolpath_summary.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

using test::make_tool;

// A flat floor at -1 mm with a ridge at -0.3 mm along y = 1 mm, and two sections on either side
// of it at the CL (ball 1 mm: the ridge is out of its reach from y = 0 and y = 2).
struct Ridge {
  Heightfield field{9, 9, 0.25, -1.0f};
  Tool tool = make_tool(ToolKind::ball, 1.0);
  Ridge() {
    for (int c = 0; c < field.cols; ++c) field.at(4, c) = -0.3f;
  }
  std::vector<Section> sections() const {
    Section a, b;
    a.points = {{0, 0, -1}, {2, 0, -1}};
    b.points = {{2, 2, -1}, {0, 2, -1}};
    return {a, b};
  }
};

TEST(Linking, LiftedLinkCrossesARidgeAtTheLeastGougeFreeHeight) {
  const Ridge ridge;
  const GougeChecker checker(ridge.field, ridge.tool);
  const LinkCheck check = [&](const Point3& a, const Point3& b) {
    return checker.gouge_between_clear_ends_mm(a, b) <= 1e-7;
  };
  ASSERT_FALSE(check({2, 0, -1}, {2, 2, -1}));  // the straight link cuts the ridge
  const LinkOptions o{.safe_z_mm = 5, .max_stay_down_mm = 3};
  const auto moves = link_sections(ridge.sections(), o, check);
  Toolpath tp;
  tp.operations.push_back({.name = "t", .tool = ridge.tool, .moves = moves});
  EXPECT_EQ(summarize(tp).retracts, 1u);  // only the final one
  // up, across, down between the sections; over the ridge top (CL -0.3) by at most 1 um + rounding
  ASSERT_EQ(moves.size(), 3u + 1u + 3u + 1u + 1u);  // approach (3), pass, link (3), pass, retract
  const Move& up = moves[4];
  const Move& across = moves[5];
  const Move& down = moves[6];
  EXPECT_EQ(up.kind, MoveKind::feed);
  EXPECT_DOUBLE_EQ(up.end.x, 2.0);
  EXPECT_DOUBLE_EQ(up.end.y, 0.0);
  EXPECT_GE(up.end.z, -0.3 - 1e-6);
  EXPECT_LE(up.end.z, -0.3 + 1.5e-3);
  EXPECT_EQ(across.end, (Point3{2, 2, up.end.z}));
  EXPECT_EQ(down.end, (Point3{2, 2, -1}));
  EXPECT_DOUBLE_EQ(down.feed_mm_per_min, o.plunge_mm_per_min);
  for (std::size_t i = 1; i < moves.size(); ++i)
    EXPECT_LE(checker.gouge_mm(moves[i - 1].end, moves[i].end), 1e-7) << i;
}

TEST(Linking, RetractsWhenLiftingIsOffOrTooHigh) {
  const Ridge ridge;
  const GougeChecker checker(ridge.field, ridge.tool);
  const LinkCheck check = [&](const Point3& a, const Point3& b) {
    return checker.gouge_between_clear_ends_mm(a, b) <= 1e-7;
  };
  for (const LinkOptions& o :
       {LinkOptions{.safe_z_mm = 5, .max_stay_down_mm = 3, .lift_links = false},
        // the ridge (-0.3) is above safe Z - approach clearance (-0.5)
        LinkOptions{.safe_z_mm = 0.5, .max_stay_down_mm = 3}}) {
    const auto moves = link_sections(ridge.sections(), o, check);
    Toolpath tp;
    tp.safe_z_mm = o.safe_z_mm;
    tp.operations.push_back({.name = "t", .tool = ridge.tool, .moves = moves});
    EXPECT_EQ(summarize(tp).retracts, 2u);
  }
}

// Regression (issue #13): on a noisy relief the zig-zag raster retracted to safe Z between
// almost every pair of passes (the straight link along the edge column cut the noise); now every
// link stays down, straight or lifted, and every move stays gouge-free.
TEST(Linking, NoisyRasterStaysDownBetweenPasses) {
  Heightfield f = test::random_relief(60, 80, 0.1, 7);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> noise(-0.2f, 0.0f);
  for (float& z : f.heights) z += noise(rng);
  const Tool tool = make_tool(ToolKind::ball, 3);
  auto op = raster_finish(f, tool, {.stepover_mm = 0.5});
  ASSERT_TRUE(op);
  Toolpath tp;
  tp.operations.push_back(*op);
  EXPECT_EQ(summarize(tp).retracts, 1u);
  const GougeChecker checker(f, tool);
  for (std::size_t i = 1; i < op->moves.size(); ++i)
    for (const auto& [a, b] : test::move_pieces(op->moves[i - 1].end, op->moves[i]))
      EXPECT_LE(checker.gouge_mm(a, b), 3e-7) << i;
}

// Links are decided on several workers (LinkOptions::check_threads) and passes on several
// workers: the moves are the same, bit for bit, for any thread count.
// Section::fine follows its points: reversed with them, rotated with a loop, and each flagged
// point's move is Move::fine.
TEST(Linking, FinePointsFollowTheirPoints) {
  Section s;
  s.points = {{0, 0, -1}, {1, 0, -1}, {2, 0, -1}, {3, 0, -1}};
  s.fine = {false, true, false, false};
  reverse_section(s);
  EXPECT_EQ(s.fine, (std::vector<bool>{false, false, true, false}));
  const auto moves = link_sections({s}, {}, {});
  std::vector<bool> fine_at_x2;
  for (const Move& m : moves)
    if (m.kind == MoveKind::feed) fine_at_x2.push_back(m.fine == (m.end.x == 1.0));
  ASSERT_FALSE(fine_at_x2.empty());
  for (const bool ok : fine_at_x2) EXPECT_TRUE(ok);
  Section loop;
  loop.closed = true;
  loop.points = {{0, 0, -1}, {1, 0, -1}, {1, 1, -1}, {0, 0, -1}};
  loop.fine = {false, false, true, false};
  std::vector<Section> one{loop};
  order_sections(one, {1.1, 1.1, 5});  // nearest point: (1, 1), index 2
  EXPECT_EQ(one[0].points.front().y, 1.0);
  EXPECT_EQ(one[0].fine, (std::vector<bool>{true, false, false, true}));
}

TEST(Linking, ThreadCountDoesNotChangeTheMoves) {
  Heightfield f = test::random_relief(70, 90, 0.1, 11);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> noise(-0.3f, 0.0f);
  for (float& z : f.heights) z += noise(rng);
  const Tool tool = make_tool(ToolKind::ball, 3);
  std::vector<std::vector<Move>> runs;
  for (const int threads : {1, 2, 3, 0}) {
    RasterOptions o{.stepover_mm = 0.4};
    o.threads = threads;
    o.arcs = true;
    o.axis = RasterAxis::xy;
    auto op = raster_finish(f, tool, o);
    ASSERT_TRUE(op);
    runs.push_back(op->moves);
  }
  for (std::size_t r = 1; r < runs.size(); ++r) {
    ASSERT_EQ(runs[r].size(), runs[0].size()) << r;
    for (std::size_t i = 0; i < runs[0].size(); ++i)
      EXPECT_EQ(runs[0][i], runs[r][i]) << "run " << r << " move " << i;
  }
  // The links between sections decided on 2 workers are those of 1 worker (straight, lifted,
  // retracted alike) for the ridge too.
  const Ridge ridge;
  const GougeChecker checker(ridge.field, ridge.tool);
  const LinkCheck check = [&](const Point3& a, const Point3& b) {
    return checker.gouge_between_clear_ends_mm(a, b) <= 1e-7;
  };
  std::vector<Section> many;
  many.reserve(12);
  for (int k = 0; k < 12; ++k) many.push_back(ridge.sections()[k % 2]);
  LinkOptions serial{.safe_z_mm = 5, .max_stay_down_mm = 3};
  LinkOptions two = serial;
  two.check_threads = 2;
  const auto a = link_sections(many, serial, check), b = link_sections(many, two, check);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace basso::cam
