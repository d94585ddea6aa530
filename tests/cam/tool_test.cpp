// Router-bit profiles h(r): the shapes, their continuity and the classic V-bit angle trap.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "basso/cam/tool.h"

namespace basso::cam {
namespace {

Tool make(ToolKind kind, double d) {
  Tool t;
  t.name = "t";
  t.kind = kind;
  t.diameter_mm = d;
  return t;
}

std::vector<Tool> every_shape() {
  std::vector<Tool> out;
  out.push_back(make(ToolKind::flat, 6));
  out.push_back(make(ToolKind::ball, 3.175));
  Tool bull = make(ToolKind::bull, 6);
  bull.corner_radius_mm = 1.0;
  out.push_back(bull);
  Tool v60 = make(ToolKind::vbit, 12.7);
  v60.included_angle_deg = 60;
  out.push_back(v60);
  Tool v90 = make(ToolKind::vbit, 6);
  v90.included_angle_deg = 90;
  v90.tip_diameter_mm = 0.5;
  out.push_back(v90);
  Tool tb = make(ToolKind::tapered_ball, 3.175);
  tb.tip_diameter_mm = 1.0;
  tb.taper_half_angle_deg = 10;
  out.push_back(tb);
  return out;
}

TEST(ToolProfile, EveryShapeStartsAtTheTipAndNeverFalls) {
  for (const Tool& t : every_shape()) {
    ASSERT_TRUE(validate(t)) << to_string(t.kind);
    EXPECT_DOUBLE_EQ(t.profile(0.0), 0.0) << to_string(t.kind);
    double prev = 0.0;
    for (int i = 0; i <= 1000; ++i) {
      const double r = t.radius_mm() * i / 1000.0;
      const double h = t.profile(r);
      EXPECT_GE(h, prev - 1e-12) << to_string(t.kind) << " r=" << r;
      prev = h;
    }
  }
}

TEST(ToolProfile, EveryShapeIsContinuous) {
  // A jump would show as a step far larger than the slope allows between close radii.
  for (const Tool& t : every_shape()) {
    const int n = 200000;
    double max_step = 0;
    for (int i = 1; i <= n; ++i) {
      const double r0 = t.radius_mm() * (i - 1) / n, r1 = t.radius_mm() * i / n;
      max_step = std::max(max_step, t.profile(r1) - t.profile(r0));
    }
    // Steepest finite slope among these bits is the 10-degree taper (1/tan 10° ≈ 5.7) or the ball
    // near its equator (sqrt growth); 1e-2 mm per 1.6e-5 mm step would be a real jump.
    EXPECT_LT(max_step, 1e-2) << to_string(t.kind);
  }
}

TEST(ToolProfile, BallIsASphere) {
  const Tool t = make(ToolKind::ball, 6);
  for (double r : {0.0, 0.5, 1.0, 2.0, 2.9, 3.0})
    EXPECT_NEAR(t.profile(r), 3.0 - std::sqrt(9.0 - r * r), 1e-12);
  EXPECT_NEAR(t.profile(3.0), 3.0, 1e-12);  // the equator: one radius above the tip
}

TEST(ToolProfile, FlatIsFlat) {
  const Tool t = make(ToolKind::flat, 6);
  for (double r : {0.0, 1.0, 3.0}) EXPECT_EQ(t.profile(r), 0.0);
}

TEST(ToolProfile, BullHasAFlatBottomAndATorusCorner) {
  Tool t = make(ToolKind::bull, 6);
  t.corner_radius_mm = 1.0;
  EXPECT_EQ(t.profile(1.9), 0.0);
  EXPECT_EQ(t.profile(2.0), 0.0);
  EXPECT_NEAR(t.profile(3.0), 1.0, 1e-12);  // the corner's quarter circle ends one rc up
  EXPECT_NEAR(t.profile(2.5), 1.0 - std::sqrt(1.0 - 0.25), 1e-12);
}

TEST(ToolProfile, SixtyDegreeVBitUsesTheIncludedAngle) {
  // The trap: a "60° V-bit" has a 60° INCLUDED angle, i.e. 30° each side of the axis. At r = 1 mm
  // its flank is 1 / tan(30°) = sqrt(3) ≈ 1.732 mm above the tip — not tan(30°) ≈ 0.577 (taking
  // 60° as the half angle) nor 1 / tan(60°) ≈ 0.577.
  Tool t = make(ToolKind::vbit, 12.7);
  t.included_angle_deg = 60;
  EXPECT_NEAR(t.profile(1.0), std::sqrt(3.0), 1e-12);
  Tool v90 = make(ToolKind::vbit, 12.7);
  v90.included_angle_deg = 90;
  EXPECT_NEAR(v90.profile(1.0), 1.0, 1e-12);  // 45° flanks
}

TEST(ToolProfile, VBitFlatTipIsFlat) {
  Tool t = make(ToolKind::vbit, 6);
  t.included_angle_deg = 90;
  t.tip_diameter_mm = 1.0;
  EXPECT_EQ(t.profile(0.4), 0.0);
  EXPECT_NEAR(t.profile(1.5), 1.0, 1e-12);
}

TEST(ToolProfile, TaperedBallIsTangentContinuous) {
  Tool t = make(ToolKind::tapered_ball, 3.175);
  t.tip_diameter_mm = 1.0;
  t.taper_half_angle_deg = 10;
  const double rb = 0.5, a = 10 * std::numbers::pi / 180;
  const double rt = rb * std::cos(a);  // where the cone leaves the ball
  // Value: the ball's height there.
  EXPECT_NEAR(t.profile(rt), rb - std::sqrt(rb * rb - rt * rt), 1e-12);
  // Slope on both sides of the joint equals the cone's 1 / tan(a).
  const double e = 1e-6;
  const double left = (t.profile(rt) - t.profile(rt - e)) / e;
  const double right = (t.profile(rt + e) - t.profile(rt)) / e;
  EXPECT_NEAR(left, 1.0 / std::tan(a), 1e-3 * (1.0 / std::tan(a)));
  EXPECT_NEAR(right, 1.0 / std::tan(a), 1e-6);
  // Inside the tip it is the ball.
  EXPECT_NEAR(t.profile(0.2), rb - std::sqrt(rb * rb - 0.04), 1e-12);
}

TEST(ToolValidate, NamesTheFieldAndListsEveryProblem) {
  Tool t = make(ToolKind::vbit, -1);
  t.name = "v";
  t.feed_mm_per_min = 0;
  auto problems = tool_problems(t);
  ASSERT_GE(problems.size(), 2u);
  EXPECT_EQ(problems[0].field, "tools[v].diameter_mm");
  EXPECT_EQ(problems[1].field, "tools[v].feed_mm_per_min");
  auto first = validate(t);
  ASSERT_FALSE(first);
  EXPECT_EQ(first.error().field, "tools[v].diameter_mm");

  Tool v = make(ToolKind::vbit, 6);
  v.included_angle_deg = 180;
  ASSERT_FALSE(validate(v));
  EXPECT_EQ(validate(v).error().field, "tools[t].included_angle_deg");
  Tool bull = make(ToolKind::bull, 6);
  bull.corner_radius_mm = 3.5;
  EXPECT_EQ(validate(bull).error().field, "tools[t].corner_radius_mm");
  Tool tb = make(ToolKind::tapered_ball, 3);
  tb.tip_diameter_mm = 1;
  tb.taper_half_angle_deg = 0;
  EXPECT_EQ(validate(tb).error().field, "tools[t].taper_half_angle_deg");
  Tool nan = make(ToolKind::ball, std::nan(""));
  EXPECT_FALSE(validate(nan));
}

TEST(ToolKindNames, RoundTripAndRejectUnknown) {
  for (auto k :
       {ToolKind::flat, ToolKind::ball, ToolKind::bull, ToolKind::vbit, ToolKind::tapered_ball})
    EXPECT_EQ(tool_kind_from_string(to_string(k)).value(), k);
  auto bad = tool_kind_from_string("spoon");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("spoon"), std::string::npos);
}

}  // namespace
}  // namespace basso::cam
