// CL maps: exact vs an independent brute force (double precision, closed-form offset profiles) on
// random heightfields, every tool shape, both borders, stock to leave; validation errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "basso/cam/cl/cl_map.h"

using namespace basso;
using namespace basso::cam;

namespace {

double rad(double deg) { return deg * std::numbers::pi / 180.0; }
double arc(double s, double x) { return s - std::sqrt(std::max(0.0, s * s - x * x)); }

// Closed forms of the offset profile h_s (cl_map.h), derived shape by shape: every profile is a
// chain of arcs and lines, offset by s along its normal, with the corners at the tip and at the
// top of the flutes rounded by radius s.
double expected_offset_profile(const Tool& t, double s, double r) {
  const double R = t.radius_mm();
  r = std::clamp(r, 0.0, R + s);
  switch (t.kind) {
    case ToolKind::flat:
      return r <= R ? 0.0 : arc(s, r - R);
    case ToolKind::ball:
      return arc(R + s, r);
    case ToolKind::bull: {
      const double flat_r = R - t.corner_radius_mm;
      return r <= flat_r ? 0.0 : arc(t.corner_radius_mm + s, r - flat_r);
    }
    case ToolKind::vbit: {
      const double a = rad(t.included_angle_deg) / 2.0;
      const double k = 1.0 / std::tan(a);
      const double tip = t.tip_diameter_mm / 2.0;
      const double top = k * (R - tip);
      if (r <= tip) return 0.0;
      if (r <= tip + s * std::cos(a)) return arc(s, r - tip);
      if (r <= R + s * std::cos(a)) return k * (r - tip) + s - s / std::sin(a);
      return top + arc(s, r - R);
    }
    case ToolKind::tapered_ball: {
      const double a = rad(t.taper_half_angle_deg);
      const double k = 1.0 / std::tan(a);
      const double rb = t.tip_diameter_mm / 2.0;
      const double rt = rb * std::cos(a);
      const double ht = rb * (1.0 - std::sin(a));
      const double top = ht + (R - rt) * k;
      if (r <= (rb + s) * std::cos(a)) return arc(rb + s, r);
      if (r <= R + s * std::cos(a)) return ht + k * (r - rt) + s - s / std::sin(a);
      return top + arc(s, r - R);
    }
  }
  return 0.0;
}

// The contract of cl_map.h, sample by sample, in double.
double brute_cl(const Heightfield& f, const Tool& t, const ClMapOptions& o, int r, int c) {
  const double s = o.stock_to_leave_mm;
  const double reach_mm = t.radius_mm() + s;
  const int P = static_cast<int>(std::floor((reach_mm + 1e-9) / f.pitch_mm));
  double best = -std::numeric_limits<double>::infinity();
  for (int dy = -P; dy <= P; ++dy)
    for (int dx = -P; dx <= P; ++dx) {
      const double d = f.pitch_mm * std::sqrt(double(dx * dx + dy * dy));
      if (d > reach_mm + 1e-9) continue;
      const int qr = r + dy, qc = c + dx;
      const bool in = qr >= 0 && qr < f.rows && qc >= 0 && qc < f.cols;
      if (!in && o.border == BorderMode::open_air) continue;
      const double z = in ? f.at(qr, qc) : 0.0;
      best = std::max(best, z + s - expected_offset_profile(t, s, std::min(d, reach_mm)));
    }
  return best;
}

Tool make_tool(ToolKind kind, double diameter, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Tool t;
  t.name = std::string(to_string(kind));
  t.kind = kind;
  t.diameter_mm = diameter;
  t.stepover_mm = 0.0;
  if (kind == ToolKind::bull) t.corner_radius_mm = diameter / 2.0 * (0.2 + 0.8 * u(rng));
  if (kind == ToolKind::vbit) {
    t.included_angle_deg = 30.0 + 120.0 * u(rng);
    t.tip_diameter_mm = u(rng) < 0.5 ? 0.0 : diameter * 0.3 * u(rng);
  }
  if (kind == ToolKind::tapered_ball) {
    t.tip_diameter_mm = diameter * (0.1 + 0.5 * u(rng));
    t.taper_half_angle_deg = 5.0 + 40.0 * u(rng);
  }
  EXPECT_TRUE(validate(t).has_value()) << t.name;
  return t;
}

// Relief-like fields: smooth waves, steps and noise, with an amplitude that may dwarf the tool.
Heightfield random_field(int rows, int cols, double pitch, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Heightfield f(rows, cols, pitch);
  const double amplitude = u(rng) < 0.5 ? 0.3 : 4.0;
  const double fx = 0.05 + 0.5 * u(rng), fy = 0.05 + 0.5 * u(rng);
  const double noise = u(rng) < 0.3 ? 1.0 : 0.05;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      double z = std::sin(fx * c + 3 * u(rng) * 0.01) * std::cos(fy * r) * 0.5 - 0.5;
      if ((r / 5 + c / 7) % 3 == 0) z -= 0.4;
      z += noise * (u(rng) - 0.5);
      f.at(r, c) = static_cast<float>(amplitude * z);
    }
  return f;
}

void expect_exact(const Heightfield& f, const Tool& t, const ClMapOptions& o) {
  const auto cl = cutter_location_map(f, t, o);
  ASSERT_TRUE(cl.has_value()) << cl.error().to_string();
  ASSERT_EQ(cl->rows, f.rows);
  ASSERT_EQ(cl->cols, f.cols);
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.cols; ++c)
      ASSERT_NEAR(cl->at(r, c), brute_cl(f, t, o, r, c), 1e-5)
          << t.name << " d=" << t.diameter_mm << " s=" << o.stock_to_leave_mm << " field " << f.rows
          << "x" << f.cols << " pitch " << f.pitch_mm << " at (" << r << ", " << c << ") border "
          << (o.border == BorderMode::open_air ? "open_air" : "stock_top");
}

constexpr ToolKind kAllKinds[] = {ToolKind::flat, ToolKind::ball, ToolKind::bull, ToolKind::vbit,
                                  ToolKind::tapered_ball};

}  // namespace

TEST(OffsetProfile, MatchesClosedFormsForEveryShape) {
  std::mt19937 rng(7);
  for (ToolKind kind : kAllKinds)
    for (int trial = 0; trial < 6; ++trial) {
      const Tool t = make_tool(kind, 1.0 + trial * 1.3, rng);
      for (double s : {0.0, 0.05, 0.4, 1.7}) {
        const double top = t.radius_mm() + s;
        for (int i = 0; i <= 200; ++i) {
          const double r = top * i / 200.0;
          // 1e-7: near the rim the profile has a vertical tangent, so rounding in r is amplified.
          ASSERT_NEAR(offset_profile(t, s, r), expected_offset_profile(t, s, r), 1e-7)
              << t.name << " s=" << s << " r=" << r;
        }
        EXPECT_NEAR(offset_profile(t, s, 0.0), 0.0, 1e-12);
      }
    }
}

TEST(OffsetProfile, ZeroStockIsTheToolProfile) {
  std::mt19937 rng(3);
  for (ToolKind kind : kAllKinds) {
    const Tool t = make_tool(kind, 4.0, rng);
    for (double r = 0; r <= 2.0; r += 0.125) EXPECT_EQ(offset_profile(t, 0.0, r), t.profile(r));
  }
}

TEST(ClMap, ExactVsBruteForceEveryShapeAndBorder) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> size(1, 30);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (ToolKind kind : kAllKinds)
    for (int trial = 0; trial < 8; ++trial) {
      const double pitch = 0.1 + 0.2 * u(rng);
      const int rows = trial == 0 ? 1 : size(rng);
      const int cols = trial == 1 ? 1 : size(rng);
      // From under one pitch to wider than the whole field.
      const double diameter = trial == 2 ? 0.15 : pitch * (1.0 + 25.0 * u(rng));
      const Tool t = make_tool(kind, diameter, rng);
      const Heightfield f = random_field(rows, cols, pitch, rng);
      for (BorderMode border : {BorderMode::open_air, BorderMode::stock_top})
        for (bool simd : {true, false})
          expect_exact(f, t,
                       {.border = border, .stock_to_leave_mm = 0.0, .threads = 2, .simd = simd});
    }
}

// Reach 40 samples: chords longer than a 64-sample pruning group, flat groups for flat bottoms.
TEST(ClMap, ExactWithLargeReach) {
  std::mt19937 rng(4242);
  int i = 0;
  for (ToolKind kind : kAllKinds) {
    const Tool t = make_tool(kind, 8.0, rng);
    const Heightfield f = random_field(20, 90, 0.1, rng);
    const BorderMode border = i++ % 2 ? BorderMode::open_air : BorderMode::stock_top;
    expect_exact(f, t, {.border = border, .threads = 2});
    if (kind == ToolKind::flat) expect_exact(f, t, {.border = border, .simd = false});
  }
}

TEST(ClMap, ExactWithStockToLeave) {
  std::mt19937 rng(999);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (ToolKind kind : kAllKinds)
    for (double s : {0.03, 0.25, 1.1}) {
      const double pitch = 0.1 + 0.15 * u(rng);
      const Tool t = make_tool(kind, 0.5 + 2.5 * u(rng), rng);
      const Heightfield f = random_field(4 + int(20 * u(rng)), 4 + int(20 * u(rng)), pitch, rng);
      const BorderMode border = u(rng) < 0.5 ? BorderMode::open_air : BorderMode::stock_top;
      expect_exact(f, t, {.border = border, .stock_to_leave_mm = s, .threads = 1});
      expect_exact(f, t, {.border = border, .stock_to_leave_mm = s, .threads = 1, .simd = false});
    }
}

TEST(ClMap, BallWithStockIsTheBiggerBallRaisedBySkin) {
  std::mt19937 rng(5);
  Tool ball = make_tool(ToolKind::ball, 2.0, rng);
  Tool bigger = ball;
  bigger.diameter_mm = 2.0 + 2 * 0.3;
  const Heightfield f = random_field(25, 19, 0.1, rng);
  const auto a = cutter_location_map(f, ball, {.stock_to_leave_mm = 0.3});
  const auto b = cutter_location_map(f, bigger, {});
  ASSERT_TRUE(a && b);
  for (std::size_t i = 0; i < f.size(); ++i) ASSERT_NEAR(a->heights[i], b->heights[i] + 0.3, 1e-5);
}

TEST(ClMap, FlatFieldGivesTheSurfaceAndTheBorderModesDiffer) {
  Tool ball;
  ball.kind = ToolKind::ball;
  ball.diameter_mm = 1.0;
  const Heightfield f(12, 9, 0.1, -2.0f);
  const auto open = cutter_location_map(f, ball, {.border = BorderMode::open_air});
  const auto stock = cutter_location_map(f, ball, {.border = BorderMode::stock_top});
  ASSERT_TRUE(open && stock);
  for (float z : open->heights) EXPECT_FLOAT_EQ(z, -2.0f);  // nothing outside to touch
  // Stock top at z = 0 one pitch beyond the left edge: the ball rides on it.
  EXPECT_NEAR(stock->at(6, 0), 0.0 - ball.profile(0.1), 1e-6);
  EXPECT_NEAR(stock->at(6, 4), 0.0 - ball.profile(0.5), 1e-6);
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_GE(stock->heights[i], open->heights[i]);
}

TEST(ClMap, StepUnderAFlatCutterIsTheDiscMaximum) {
  Tool flat;
  flat.diameter_mm = 1.0;  // radius 5 samples at 0.1 mm
  Heightfield f(20, 20, 0.1, -1.0f);
  f.at(10, 10) = 0.5f;
  const auto cl = cutter_location_map(f, flat, {});
  ASSERT_TRUE(cl);
  for (int r = 0; r < 20; ++r)
    for (int c = 0; c < 20; ++c) {
      const bool reach = (r - 10) * (r - 10) + (c - 10) * (c - 10) <= 25;
      EXPECT_FLOAT_EQ(cl->at(r, c), reach ? 0.5f : -1.0f) << r << "," << c;
    }
}

TEST(ClMap, MaskedSamplesAreSurface) {
  std::mt19937 rng(11);
  Tool ball = make_tool(ToolKind::ball, 1.2, rng);
  Heightfield f = random_field(15, 17, 0.1, rng);
  const auto plain = cutter_location_map(f, ball, {});
  f.mask.assign(f.size(), 1);
  for (std::size_t i = 0; i < f.size(); i += 3) f.mask[i] = 0;
  const auto masked = cutter_location_map(f, ball, {});
  ASSERT_TRUE(plain && masked);
  EXPECT_EQ(plain->heights, masked->heights);
  EXPECT_EQ(masked->mask, f.mask);  // same grid, mask carried along
}

TEST(ClMap, RowMatchesTheFullMapAndThreadCountDoesNotMatter) {
  std::mt19937 rng(21);
  for (ToolKind kind : kAllKinds) {
    const Tool t = make_tool(kind, 2.2, rng);
    const Heightfield f = random_field(33, 41, 0.1, rng);
    const ClMapOptions one{.border = BorderMode::stock_top, .stock_to_leave_mm = 0.2, .threads = 1};
    ClMapOptions two = one;
    two.threads = 2;
    ClMapOptions portable = two;
    portable.simd = false;
    const auto a = cutter_location_map(f, t, one);
    const auto b = cutter_location_map(f, t, two);
    const auto p = cutter_location_map(f, t, portable);
    ASSERT_TRUE(a && b && p);
    EXPECT_EQ(a->heights, b->heights);
    EXPECT_EQ(a->heights, p->heights);  // the same float operations, bit for bit
    for (int r : {0, 7, 32}) {
      const auto row = cutter_location_row(f, t, r, one);
      ASSERT_TRUE(row);
      ASSERT_EQ(row->size(), 41u);
      for (int c = 0; c < 41; ++c) EXPECT_EQ((*row)[c], a->at(r, c));
    }
  }
}

// cutter_location_rows shares padded bands between rows: every row equals the single-row CL, bit
// for bit, whatever the rows' order, spacing (inside a band, across bands) and thread count.
TEST(ClMap, RowsMatchSingleRowsInAnyOrderAndBand) {
  std::mt19937 rng(23);
  for (ToolKind kind : kAllKinds) {
    const Tool t = make_tool(kind, 1.6, rng);
    const Heightfield f = random_field(150, 23, 0.1, rng);
    for (int trial = 0; trial < 4; ++trial) {
      std::vector<int> rows;
      std::uniform_int_distribution<int> pick(0, f.rows - 1), count(1, 30);
      for (int n = count(rng); n > 0; --n) rows.push_back(pick(rng));
      if (trial % 2 == 0) std::sort(rows.begin(), rows.end());  // the raster's case
      const ClMapOptions o{.border = trial < 2 ? BorderMode::stock_top : BorderMode::open_air,
                           .stock_to_leave_mm = 0.1 * trial,
                           .threads = 1 + trial % 2};
      const auto many = cutter_location_rows(f, t, rows, o);
      ASSERT_TRUE(many);
      ASSERT_EQ(many->size(), rows.size());
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const auto one = cutter_location_row(f, t, rows[i], o);
        ASSERT_TRUE(one);
        EXPECT_EQ((*many)[i], *one) << "row " << rows[i];
      }
    }
  }
}

TEST(ClMap, RowsRejectBadRowsAndHeights) {
  Tool ball;
  ball.kind = ToolKind::ball;
  ball.diameter_mm = 1.0;
  Heightfield f(40, 5, 0.1, 0.0f);
  const std::vector<int> outside{3, 40};
  const auto far = cutter_location_rows(f, ball, outside);
  ASSERT_FALSE(far);
  EXPECT_EQ(far.error().code, ErrorCode::invalid_argument);
  EXPECT_NE(far.error().message.find("row 40"), std::string::npos);
  f.at(30, 2) = std::numeric_limits<float>::infinity();
  const std::vector<int> near_bad{2, 28}, clear_of_it{2, 10};
  const auto bad = cutter_location_rows(f, ball, near_bad);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("row 30, col 2"), std::string::npos);
  EXPECT_TRUE(cutter_location_rows(f, ball, clear_of_it));  // beyond the reach of both rows
}

TEST(ClMap, RejectsBadInput) {
  Tool ball;
  ball.kind = ToolKind::ball;
  ball.diameter_mm = 1.0;
  const Heightfield f(5, 5, 0.1, 0.0f);
  const auto code = [](const auto& result) { return result.error().code; };

  Tool bad_tool = ball;
  bad_tool.diameter_mm = -1.0;
  ASSERT_FALSE(cutter_location_map(f, bad_tool));
  EXPECT_EQ(code(cutter_location_map(f, bad_tool)), ErrorCode::invalid_argument);
  EXPECT_NE(cutter_location_map(f, bad_tool).error().field.find("diameter_mm"), std::string::npos);
  EXPECT_EQ(code(cutter_location_row(f, bad_tool, 0)), ErrorCode::invalid_argument);

  EXPECT_EQ(code(cutter_location_map(Heightfield{}, ball)), ErrorCode::invalid_argument);
  Heightfield short_field = f;
  short_field.heights.pop_back();
  EXPECT_EQ(code(cutter_location_map(short_field, ball)), ErrorCode::invalid_argument);
  Heightfield zero_pitch = f;
  zero_pitch.pitch_mm = 0.0;
  EXPECT_EQ(code(cutter_location_map(zero_pitch, ball)), ErrorCode::invalid_argument);
  Heightfield nan_height = f;
  nan_height.at(2, 3) = std::numeric_limits<float>::quiet_NaN();
  const auto nan_result = cutter_location_map(nan_height, ball);
  ASSERT_FALSE(nan_result);
  EXPECT_NE(nan_result.error().message.find("row 2, col 3"), std::string::npos);
  EXPECT_EQ(code(cutter_location_row(nan_height, ball, 1)), ErrorCode::invalid_argument);

  for (double s :
       {-0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(code(cutter_location_map(f, ball, {.stock_to_leave_mm = s})),
              ErrorCode::invalid_argument);
    EXPECT_EQ(code(cutter_location_row(f, ball, 0, {.stock_to_leave_mm = s})),
              ErrorCode::invalid_argument);
  }
  EXPECT_EQ(code(cutter_location_map(f, ball, {.threads = -1})), ErrorCode::invalid_argument);
  EXPECT_EQ(code(cutter_location_row(f, ball, 5)), ErrorCode::invalid_argument);
  EXPECT_EQ(code(cutter_location_row(f, ball, -1)), ErrorCode::invalid_argument);

  Heightfield fine(3, 3, 1e-4, 0.0f);
  EXPECT_EQ(code(cutter_location_map(fine, ball)), ErrorCode::too_large);
}
