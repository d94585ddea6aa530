#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "basso/cam/arc_geometry.h"
#include "basso/cam/simulate/run_time_planner.h"

namespace basso::cam {
namespace {

MachineProfile profile(double accel, double rate_mm_per_min = 60000.0, double deviation = 0.01) {
  MachineProfile m;
  m.name = "test";
  m.max_rate_mm_per_min = {rate_mm_per_min, rate_mm_per_min, rate_mm_per_min};
  m.accel_mm_per_s2 = {accel, accel, accel};
  m.junction_deviation_mm = deviation;
  return m;
}

Move feed_to(double x, double y, double z, double feed) {
  Move m{MoveKind::feed, {x, y, z}};
  m.feed_mm_per_min = feed;
  return m;
}

Toolpath program(std::vector<Move> moves) {
  Toolpath tp;
  tp.operations.emplace_back();
  tp.operations[0].moves = std::move(moves);
  return tp;
}

double planned(const Toolpath& tp, const MachineProfile& m) {
  auto e = estimate_run_time(tp, m);
  EXPECT_TRUE(e) << (e ? "" : e.error().to_string());
  return e ? e->planned_s : -1.0;
}

TEST(RunTimePlanner, LongMoveReachesFeed) {
  // 100 mm at 20 mm/s with 100 mm/s^2: t = L/v + v/a.
  const double L = 100, v = 20, a = 100;
  EXPECT_NEAR(planned(program({feed_to(L, 0, 0, v * 60)}), profile(a)), L / v + v / a, 1e-9);
}

TEST(RunTimePlanner, ShortMoveNeverReachesFeed) {
  // 1 mm at 100 mm/s with 50 mm/s^2 (needs 100 mm to reach v): t = 2 sqrt(L/a).
  const double L = 1, a = 50;
  EXPECT_NEAR(planned(program({feed_to(0, L, 0, 6000)}), profile(a)), 2 * std::sqrt(L / a), 1e-9);
}

TEST(RunTimePlanner, SquareWithRightAngleCornersAtJunctionDeviation) {
  const double s = 50, v = 40, a = 200, delta = 0.05;
  const auto m = profile(a, 60000, delta);
  auto tp = program({feed_to(s, 0, 0, v * 60), feed_to(s, s, 0, v * 60), feed_to(0, s, 0, v * 60),
                     feed_to(0, 0, 0, v * 60)});
  // GRBL: the junction acceleration is the axis limit along the junction vector (1, 1)/sqrt 2,
  // i.e. a*sqrt 2; sin(theta/2) = sqrt(1/2) for 90 degree corners.
  const double sin_half = std::sqrt(0.5);
  const double vj = std::sqrt(a * std::sqrt(2.0) * delta * sin_half / (1 - sin_half));
  ASSERT_LT(vj, v);
  // Each side: L/v plus (v - v0)^2 / (2 a v) for every ramp from v0 up to v (and down).
  auto ramp = [&](double v0) { return (v - v0) * (v - v0) / (2 * a * v); };
  const double expected = 4 * s / v + 2 * ramp(0) + 6 * ramp(vj);
  EXPECT_NEAR(planned(tp, m), expected, 1e-9);
}

TEST(RunTimePlanner, ArcIsSplitByArcToleranceAndRunsAtFeed) {
  const double r = 10, v = 10, a = 100;
  auto m = profile(a);
  Move circle{MoveKind::arc_ccw, {r, 0, 0}};
  circle.center = {0, 0, 0};
  circle.feed_mm_per_min = v * 60;
  // GRBL mc_arc: segments = floor(0.5 * angle * r / sqrt(tol (2r - tol))).
  const std::size_t n = grbl_arc_segments({r, 0, 0}, circle, m.arc_tolerance_mm);
  EXPECT_EQ(n, static_cast<std::size_t>(
                   std::floor(std::numbers::pi * r / std::sqrt(0.002 * (2 * r - 0.002)))));
  const double chords = n * 2 * r * std::sin(std::numbers::pi / n);
  // Junctions between chords allow more than v, so: the polygon at feed plus one ramp up and down.
  // (The ramps run over the first and last chords, which point almost along Y; their axis-limited
  // acceleration a / cos(tilt) is a hair above a, hence the 1e-4 s tolerance.)
  auto est = estimate_run_time(program({circle}), m, {r, 0, 0});
  ASSERT_TRUE(est);
  EXPECT_NEAR(est->planned_s, chords / v + v / a, 1e-4);
  EXPECT_LE(est->planned_s, chords / v + v / a);
  EXPECT_EQ(est->blocks, n);
  EXPECT_NEAR(est->feed_only_s, 2 * std::numbers::pi * r / v, 1e-9);
}

TEST(RunTimePlanner, LookAheadLimitsSpeedOnTinySegments) {
  // 200 collinear 0.1 mm segments: with 15 blocks the planner must be able to stop within 1.5 mm.
  const double a = 10, v = 50;
  std::vector<Move> moves;
  for (int i = 1; i <= 200; ++i) moves.push_back(feed_to(0.1 * i, 0, 0, v * 60));
  auto m = profile(a);
  const double with_15 = planned(program(moves), m);
  m.planner_blocks = 1000;
  const double unlimited = planned(program(moves), m);
  EXPECT_NEAR(unlimited, 2 * std::sqrt(20.0 / a), 1e-6);  // one 20 mm move, never reaching v
  EXPECT_GT(with_15, unlimited * 1.5);
}

std::vector<Move> random_program(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> pos(-20, 20), feed(100, 3000);
  std::vector<Move> moves;
  for (int i = 0; i < n; ++i) {
    Move m = feed_to(pos(rng), pos(rng), pos(rng) / 4, feed(rng));
    if (i % 7 == 0) m.kind = MoveKind::rapid;
    moves.push_back(m);
  }
  return moves;
}

TEST(RunTimePlannerProperties, MoreAccelerationOrDeviationOrLookAheadIsNeverSlower) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const auto tp = program(random_program(rng, 60));
    const double base = planned(tp, profile(50, 5000, 0.01));
    EXPECT_LE(planned(tp, profile(100, 5000, 0.01)), base + 1e-9);
    EXPECT_LE(planned(tp, profile(50, 5000, 0.05)), base + 1e-9);
    EXPECT_LE(planned(tp, profile(50, 10000, 0.01)), base + 1e-9);
    auto longer = profile(50, 5000, 0.01);
    longer.planner_blocks = 40;
    EXPECT_LE(planned(tp, longer), base + 1e-9);
    // Never faster than feed-only, which ignores acceleration.
    auto est = estimate_run_time(tp, profile(50, 5000, 0.01));
    ASSERT_TRUE(est);
    EXPECT_GE(est->planned_s, est->feed_only_s - 1e-9);
  }
}

TEST(RunTimePlannerIncremental, FinalBlocksAddUpAndJoinUp) {
  std::mt19937 rng(3);
  const auto moves = random_program(rng, 100);
  const auto m = profile(80, 6000, 0.02);
  MotionPlanner planner(m);
  std::vector<PlannedBlock> blocks;
  for (const Move& mv : moves) {
    planner.push(mv);
    EXPECT_LE(planner.pending_blocks(), static_cast<std::size_t>(m.planner_blocks));
    for (auto& b : planner.take_final()) blocks.push_back(b);
  }
  planner.flush();
  for (auto& b : planner.take_final()) blocks.push_back(b);
  ASSERT_FALSE(blocks.empty());
  EXPECT_DOUBLE_EQ(blocks.front().start_s, 0.0);
  EXPECT_DOUBLE_EQ(blocks.front().entry_mm_per_s, 0.0);
  EXPECT_DOUBLE_EQ(blocks.back().exit_mm_per_s, 0.0);
  for (std::size_t i = 1; i < blocks.size(); ++i) {
    EXPECT_NEAR(blocks[i].start_s, blocks[i - 1].end_s(), 1e-9);
    EXPECT_NEAR(blocks[i].entry_mm_per_s, blocks[i - 1].exit_mm_per_s, 1e-9);
    EXPECT_EQ(blocks[i].start, blocks[i - 1].end);
    EXPECT_LE(blocks[i].entry_mm_per_s, blocks[i].nominal_mm_per_s + 1e-9);
    // Feasible ramps: |v1^2 - v0^2| <= 2 a L.
    const auto& b = blocks[i];
    EXPECT_LE(std::abs(b.exit_mm_per_s * b.exit_mm_per_s - b.entry_mm_per_s * b.entry_mm_per_s),
              2 * b.accel_mm_per_s2 * b.length_mm + 1e-6);
  }
  auto est = estimate_run_time(program(moves), m);
  ASSERT_TRUE(est);
  EXPECT_NEAR(blocks.back().end_s(), est->planned_s, 1e-9);
  // position_at runs from start to end of a block.
  const auto& b = blocks[blocks.size() / 2];
  EXPECT_EQ(position_at(b, 0.0), b.start);
  EXPECT_EQ(position_at(b, b.duration_s), b.end);
  EXPECT_NEAR(distance_at(b, b.duration_s / 2), distance_at(b, b.duration_s / 2), 0);
  EXPECT_GT(distance_at(b, b.duration_s / 2), 0.0);
  EXPECT_LT(distance_at(b, b.duration_s / 2), b.length_mm);
}

TEST(RunTimePlannerIncremental, DwellsStopTheMachineAndWaitUntilLeavesAGap) {
  MotionPlanner planner(profile(100));
  planner.push(feed_to(10, 0, 0, 600));
  Move dwell{MoveKind::dwell, {10, 0, 0}};
  dwell.dwell_s = 2.0;
  planner.push(dwell);
  auto blocks = planner.take_final();
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_DOUBLE_EQ(blocks[0].exit_mm_per_s, 0.0);
  EXPECT_EQ(blocks[1].kind, MoveKind::dwell);
  EXPECT_DOUBLE_EQ(blocks[1].duration_s, 2.0);
  planner.wait_until(100.0);
  planner.push(feed_to(20, 0, 0, 600));
  planner.flush();
  blocks = planner.take_final();
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_DOUBLE_EQ(blocks[0].start_s, 100.0);
}

TEST(RunTimePlanner, FeedOnlyTimeIsLengthOverFeed) {
  auto est =
      estimate_run_time(program({feed_to(30, 40, 0, 600), feed_to(30, 40, -5, 300)}), profile(100));
  ASSERT_TRUE(est);
  EXPECT_NEAR(est->feed_only_s, 50.0 / 10.0 + 5.0 / 5.0, 1e-12);
  EXPECT_NEAR(est->length_mm, 55.0, 1e-12);
  EXPECT_EQ(est->moves, 2u);
}

TEST(RunTimePlanner, RapidsRunAtTheAxisLimitedRate) {
  auto m = profile(1e6);
  m.max_rate_mm_per_min = {6000, 6000, 600};
  // Pure Z rapid of 10 mm at 10 mm/s (with nearly infinite acceleration).
  auto est = estimate_run_time(program({Move{MoveKind::rapid, {0, 0, -10}}}), m);
  ASSERT_TRUE(est);
  EXPECT_NEAR(est->planned_s, 1.0, 1e-4);
  EXPECT_NEAR(est->feed_only_s, 1.0, 1e-12);
}

}  // namespace
}  // namespace basso::cam
