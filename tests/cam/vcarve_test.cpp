// V-carving: for a rectangle, a disc, a ring and a star with 60° and 90° bits, both methods, the
// dry-run carved surface matches the exact z* = -min(d, r_max)/tan(θ/2) (d by brute force over the
// outline's segments) within max(0.02 mm, pitch/tan(θ/2)); nothing is cut outside the outline; a
// rectangle's centreline is cut at half-width/tan(θ/2); bad outlines and tools are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "basso/cam/simulate/dry_run.h"
#include "basso/cam/strategy/vcarve.h"

namespace basso::cam {
namespace {

Tool vbit(double angle, double diameter = 25.0) {
  Tool t;
  t.name = "v" + std::to_string(static_cast<int>(angle));
  t.kind = ToolKind::vbit;
  t.diameter_mm = diameter;
  t.included_angle_deg = angle;
  t.flute_length_mm = 30;
  return t;
}

Tool flat(double d) {
  Tool t;
  t.name = "flat";
  t.kind = ToolKind::flat;
  t.diameter_mm = d;
  return t;
}

std::vector<Point2> circle(double cx, double cy, double r, int n, bool ccw = true) {
  std::vector<Point2> p;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n * (ccw ? 1 : -1);
    p.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return p;
}

Outline rectangle(double w, double h) { return {{{{0, 0}, {w, 0}, {w, h}, {0, h}}}}; }
Outline disc() { return {{circle(0, 0, 6, 180)}}; }
Outline ring() { return {{circle(0, 0, 8, 180), circle(0, 0, 4, 120, false)}}; }
Outline star() {
  std::vector<Point2> p;
  for (int k = 0; k < 10; ++k) {
    const double a = std::numbers::pi / 2 + std::numbers::pi * k / 5, r = k % 2 ? 3.5 : 9.0;
    p.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return {{p}};
}

// Brute force: the even-odd inside test and the distance to the nearest segment.
double exact_distance(const Outline& o, double x, double y, bool& in) {
  double d = 1e300;
  in = false;
  for (const auto& loop : o.loops)
    for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
      const Point2 &a = loop[j], &b = loop[i];
      if ((a.y > y) != (b.y > y) && x < (b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x) in = !in;
      const double ux = b.x - a.x, uy = b.y - a.y;
      const double t =
          std::clamp(((x - a.x) * ux + (y - a.y) * uy) / (ux * ux + uy * uy), 0.0, 1.0);
      d = std::min(d, std::hypot(x - a.x - t * ux, y - a.y - t * uy));
    }
  return d;
}

struct Carved {
  double worst = 0;         // largest |carved - z*| inside, mm
  double outside_cut = 0;   // deepest cut outside the outline, mm (>= 0)
  double gouge = 0;         // deepest point below z*, mm
  double within_share = 0;  // inside samples within the tolerance
  double wall_share = 0;    // the same over the walls (d <= r_max), where the V-bit alone cuts
};

Carved carve_and_compare(const Outline& o, const Tool& bit, const VcarveOptions& opt, double tol) {
  auto ops = vcarve(o, bit, opt);
  EXPECT_TRUE(ops) << ops.error().to_string();
  auto target = vcarve_target(o, bit, opt);
  EXPECT_TRUE(target);
  if (!ops || !target) return {};
  Toolpath tp{.operations = *ops, .safe_z_mm = opt.safe_z_mm};
  DryRunOptions d;
  d.stock.thickness_mm = 40;
  auto run = dry_run(tp, d, &*target);
  EXPECT_TRUE(run) << run.error().to_string();
  if (!run) return {};
  const double t = std::tan(bit.included_angle_deg * std::numbers::pi / 360);
  const double r_max = vcarve_max_half_width_mm(bit, opt);
  Carved c;
  std::size_t inside = 0, within = 0, walls = 0, walls_within = 0;
  const Heightfield& s = run->stock;
  for (int r = 0; r < s.rows; ++r)
    for (int k = 0; k < s.cols; ++k) {
      bool in = false;
      const double dist = exact_distance(o, s.x_mm(k), s.y_mm(r), in);
      const double z = s.at(r, k);
      if (!in) {
        c.outside_cut = std::max(c.outside_cut, -z);
        continue;
      }
      const double want = -std::min(dist, r_max) / t;
      c.worst = std::max(c.worst, std::abs(z - want));
      c.gouge = std::max(c.gouge, want - z);
      ++inside;
      within += std::abs(z - want) <= tol;
      if (dist <= r_max) ++walls, walls_within += std::abs(z - want) <= tol;
    }
  c.within_share = inside ? static_cast<double>(within) / inside : 0;
  c.wall_share = walls ? static_cast<double>(walls_within) / walls : 0;
  return c;
}

struct Case {
  const char* shape;
  double angle;
  VcarveMethod method;
};

class VcarveShapes : public ::testing::TestWithParam<Case> {};

TEST_P(VcarveShapes, DryRunMatchesExactTargetAndCutsNothingOutside) {
  const Case& k = GetParam();
  const std::string shape = k.shape;
  const Outline o = shape == "rectangle" ? rectangle(20, 10)
                    : shape == "disc"    ? disc()
                    : shape == "ring"    ? ring()
                                         : star();
  VcarveOptions opt;
  opt.method = k.method;
  opt.pitch_mm = 0.1;
  const Tool bit = vbit(k.angle);
  const double tol = std::max(0.02, opt.pitch_mm / std::tan(k.angle * std::numbers::pi / 360));
  const Carved c = carve_and_compare(o, bit, opt, tol);
  EXPECT_LE(c.worst, tol) << shape << " " << k.angle;
  EXPECT_LE(c.outside_cut, 1e-3) << shape;  // 1 µm: sampled medial edges of polygonal arcs
  EXPECT_GT(c.within_share, 0.999);
}

INSTANTIATE_TEST_SUITE_P(
    All, VcarveShapes,
    ::testing::Values(
        Case{"rectangle", 60, VcarveMethod::vector}, Case{"rectangle", 90, VcarveMethod::vector},
        Case{"disc", 60, VcarveMethod::vector}, Case{"disc", 90, VcarveMethod::vector},
        Case{"ring", 60, VcarveMethod::vector}, Case{"ring", 90, VcarveMethod::vector},
        Case{"star", 60, VcarveMethod::vector}, Case{"star", 90, VcarveMethod::vector},
        Case{"rectangle", 60, VcarveMethod::raster}, Case{"disc", 90, VcarveMethod::raster},
        Case{"ring", 60, VcarveMethod::raster}, Case{"star", 90, VcarveMethod::raster}),
    [](const ::testing::TestParamInfo<Case>& p) {
      return std::string(p.param.shape) + std::to_string(static_cast<int>(p.param.angle)) +
             (p.param.method == VcarveMethod::vector ? "Vector" : "Raster");
    });

TEST(Vcarve, RectangleCentrelineDepthIsHalfWidthOverTan) {
  for (double angle : {60.0, 90.0}) {
    auto ops = vcarve(rectangle(30, 8), vbit(angle), {});
    ASSERT_TRUE(ops) << ops.error().to_string();
    double deepest = 0;
    for (const auto& m : ops->back().moves) deepest = std::min(deepest, m.end.z);
    EXPECT_NEAR(deepest, -4.0 / std::tan(angle * std::numbers::pi / 360), 1e-6) << angle;
  }
}

TEST(Vcarve, MaxDepthClearsTheFloorWithTheFlatMillWithoutGouging) {
  VcarveOptions opt;
  opt.max_depth_mm = 2.0;
  opt.clearing_tool = flat(1.0);
  const Tool bit = vbit(60);
  const double tol = std::max(0.02, opt.pitch_mm / std::tan(std::numbers::pi / 6));
  auto ops = vcarve(rectangle(20, 10), bit, opt);
  ASSERT_TRUE(ops) << ops.error().to_string();
  ASSERT_EQ(ops->size(), 2u);
  EXPECT_EQ(ops->front().tool.kind, ToolKind::flat);
  const Carved c = carve_and_compare(rectangle(20, 10), bit, opt, tol);
  EXPECT_LE(c.gouge, tol);
  EXPECT_LE(c.outside_cut, 1e-4);
  EXPECT_GT(c.wall_share, 0.999);
  EXPECT_GT(c.within_share, 0.98);  // a round flat mill leaves the floor's corners
}

TEST(Vcarve, VectorMethodRefusesAFloorWithoutAClearingTool) {
  VcarveOptions opt;
  opt.max_depth_mm = 1.0;
  auto ops = vcarve(rectangle(20, 10), vbit(60), opt);
  ASSERT_FALSE(ops);
  EXPECT_NE(ops.error().message.find("clearing tool"), std::string::npos);
}

TEST(Vcarve, OpenPolylineIsAClearError) {
  auto o = outline_from_polylines({{{0, 0}, {10, 0}, {10, 10}}});
  ASSERT_FALSE(o);
  EXPECT_EQ(o.error().code, ErrorCode::invalid_argument);
  EXPECT_NE(o.error().message.find("polyline 0 is open"), std::string::npos) << o.error().message;
  auto closed = outline_from_polylines({{{0, 0}, {10, 0}, {10, 10}, {0, 0}}});
  ASSERT_TRUE(closed);
  EXPECT_EQ(closed->loops.size(), 1u);
}

TEST(Vcarve, RefusesBadOutlinesAndTools) {
  const auto message = [](const Outline& o, const Tool& t) {
    auto r = vcarve(o, t, {});
    return r ? std::string() : r.error().message;
  };
  EXPECT_NE(message({}, vbit(60)).find("empty"), std::string::npos);
  EXPECT_NE(message({{{{0, 0}, {10, 10}, {10, 0}, {0, 5}}}}, vbit(60)).find("crosses"),
            std::string::npos);
  EXPECT_NE(message({{{{0, 0}, {1, 0}}}}, vbit(60)).find("at least 3"), std::string::npos);
  EXPECT_NE(message(rectangle(5, 5), flat(3)).find("needs a V-bit"), std::string::npos);
  Tool blunt = vbit(60);
  blunt.tip_diameter_mm = 0.5;
  EXPECT_NE(message(rectangle(5, 5), blunt).find("sharp"), std::string::npos);
  VcarveOptions opt;
  opt.clearing_tool = vbit(90);
  auto r = vcarve(rectangle(5, 5), vbit(60), opt);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("flat end mill"), std::string::npos);
}

TEST(Vcarve, OutlineOfMaskTracesThePartAndCarvesInsideIt) {
  Heightfield f(81, 121, 0.1, 0.0f);
  f.mask.assign(f.size(), 0);
  for (int r = 20; r <= 60; ++r)
    for (int c = 20; c <= 100; ++c) f.mask[f.index(r, c)] = 1;
  auto o = outline_of_mask(f);
  ASSERT_TRUE(o) << o.error().to_string();
  ASSERT_EQ(o->loops.size(), 1u);
  // Marching squares half way between part and background: an 8.1 x 4.1 mm rectangle (with
  // cut corners), whose centreline is 2.05 mm from the long edges.
  auto ops = vcarve(*o, vbit(90), {});
  ASSERT_TRUE(ops);
  double deepest = 0;
  for (const auto& m : ops->back().moves) deepest = std::min(deepest, m.end.z);
  EXPECT_NEAR(deepest, -2.05, 0.06);
  Heightfield none(4, 4, 0.1, 0.0f);
  EXPECT_FALSE(outline_of_mask(none));
}

}  // namespace
}  // namespace basso::cam
