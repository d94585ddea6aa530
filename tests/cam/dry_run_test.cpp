#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <random>

#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/simulate/dry_run.h"
#include "basso/cam/simulate/dry_run_output.h"

namespace basso::cam {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Tool make_tool(ToolKind kind) {
  Tool t;
  t.name = std::string(to_string(kind));
  t.kind = kind;
  t.diameter_mm = 3.0;
  switch (kind) {
    case ToolKind::bull:
      t.corner_radius_mm = 0.5;
      break;
    case ToolKind::vbit:
      t.included_angle_deg = 60;
      t.tip_diameter_mm = 0.4;
      break;
    case ToolKind::tapered_ball:
      t.tip_diameter_mm = 1.0;
      t.taper_half_angle_deg = 15;
      break;
    default:
      break;
  }
  return t;
}

// Independent brute force: dense sampling of the segment, then golden refinement of the best
// bracket (the function is convex in the segment parameter).
double brute_swept(const Tool& tool, const Point3& p0, const Point3& p1, double qx, double qy) {
  const double R = tool.radius_mm();
  auto f = [&](double t) {
    const double x = p0.x + t * (p1.x - p0.x), y = p0.y + t * (p1.y - p0.y),
                 z = p0.z + t * (p1.z - p0.z);
    const double d = std::hypot(qx - x, qy - y);
    return d <= R ? z + tool.profile(d) : kInf;
  };
  const int n = 20000;
  double best = kInf;
  int best_i = -1;
  for (int i = 0; i <= n; ++i) {
    const double t = double(i) / n, v = f(t);
    if (v < best) best = v, best_i = i;
    // Where the footprint starts or ends between two samples, the minimum may sit right on its
    // edge (flat end mills): bisect for the edge.
    if (i > 0 && (std::isinf(v) != std::isinf(f(t - 1.0 / n)))) {
      double in = std::isinf(v) ? t - 1.0 / n : t, out = std::isinf(v) ? t : t - 1.0 / n;
      for (int it = 0; it < 100; ++it) {
        const double mid = 0.5 * (in + out);
        (std::isinf(f(mid)) ? out : in) = mid;
      }
      best = std::min(best, f(in));
    }
  }
  if (best_i < 0) return kInf;
  double a = std::max(0.0, (best_i - 1.0) / n), b = std::min(1.0, (best_i + 1.0) / n);
  for (int it = 0; it < 200; ++it) {
    const double m1 = a + (b - a) / 3, m2 = b - (b - a) / 3;
    if (f(m1) <= f(m2))
      b = m2;
    else
      a = m1;
  }
  return std::min(best, f(0.5 * (a + b)));
}

TEST(SweptCutter, MatchesBruteForceForEveryToolKind) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-3, 3), z(-2, 0.5), off(-2, 2);
  for (ToolKind kind :
       {ToolKind::flat, ToolKind::ball, ToolKind::bull, ToolKind::vbit, ToolKind::tapered_ball}) {
    const Tool tool = make_tool(kind);
    int compared = 0;
    for (int trial = 0; trial < 400; ++trial) {
      Point3 p0{pos(rng), pos(rng), z(rng)}, p1{pos(rng), pos(rng), z(rng)};
      if (trial % 5 == 0) p1.z = p0.z;               // horizontal
      if (trial % 7 == 0) p1.x = p0.x, p1.y = p0.y;  // vertical
      if (trial % 11 == 0) p1.y = p0.y;              // along X
      const double qx = 0.5 * (p0.x + p1.x) + off(rng), qy = 0.5 * (p0.y + p1.y) + off(rng);
      const double exact = swept_cutter_height(tool, p0, p1, qx, qy);
      const double brute = brute_swept(tool, p0, p1, qx, qy);
      if (brute == kInf) {
        EXPECT_EQ(exact, kInf) << to_string(kind) << " trial " << trial;
        continue;
      }
      ASSERT_NE(exact, kInf) << to_string(kind) << " trial " << trial;
      EXPECT_NEAR(exact, brute, 1e-7) << to_string(kind) << " trial " << trial;
      ++compared;
    }
    EXPECT_GT(compared, 150) << to_string(kind);
  }
}

TEST(SweptCutter, SteepVBitAndFlatEndMillPickTheLowEnd) {
  const Tool flat = make_tool(ToolKind::flat);
  // A ramp from z=0 to z=-1 over 2 mm: a flat end mill's lowest point over a sample 1 mm past the
  // start along the ramp is the deepest tip position still within R = 1.5 mm: the end.
  EXPECT_DOUBLE_EQ(swept_cutter_height(flat, {0, 0, 0}, {2, 0, -1}, 1.0, 0.0), -1.0);
  EXPECT_DOUBLE_EQ(swept_cutter_height(flat, {0, 0, 0}, {2, 0, -1}, -1.0, 0.0), -0.25);
  EXPECT_EQ(swept_cutter_height(flat, {0, 0, 0}, {2, 0, -1}, -1.6, 0.0), kInf);
}

Toolpath program(std::vector<Move> moves) {
  Toolpath tp;
  tp.operations.emplace_back();
  tp.operations[0].moves = std::move(moves);
  return tp;
}

Move mv(MoveKind kind, double x, double y, double z, double feed = 600, int line = 0) {
  Move m{kind, {x, y, z}};
  m.feed_mm_per_min = feed;
  m.source_line = line;
  return m;
}

DryRunOptions small_stock(double size = 6.0, double pitch = 0.1) {
  DryRunOptions o;
  o.stock.size_x_mm = size;
  o.stock.size_y_mm = size;
  o.stock.thickness_mm = 5;
  o.stock.pitch_mm = pitch;
  return o;
}

TEST(DryRun, BallGrooveHasTheToolProfileAcrossIt) {
  const Tool ball = make_tool(ToolKind::ball);
  auto tp = program({mv(MoveKind::rapid, -2, 3, 1), mv(MoveKind::feed, -2, 3, -1),
                     mv(MoveKind::feed, 8, 3, -1), mv(MoveKind::rapid, 8, 3, 1)});
  auto r = dry_run(tp, ball, small_stock());
  ASSERT_TRUE(r) << r.error().to_string();
  const Heightfield& s = r->stock;
  for (int row = 0; row < s.rows; ++row) {
    const double dy = std::abs(s.y_mm(row) - 3.0);
    const double expected = dy <= 1.5 ? std::min(0.0, -1.0 + ball.profile(dy)) : 0.0;
    EXPECT_NEAR(s.at(row, 30), expected, 1e-6) << "row " << row;
  }
  EXPECT_EQ(r->rapid_into_material_count, 0u);
  EXPECT_GT(r->removed_volume_mm3, 0.0);
}

TEST(DryRun, GridEqualsPerSampleBruteForceOverAllSegments) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-1, 5), z(-1.5, 0.3);
  for (ToolKind kind : {ToolKind::ball, ToolKind::vbit, ToolKind::bull}) {
    const Tool tool = make_tool(kind);
    std::vector<Move> moves;
    for (int i = 0; i < 25; ++i) {
      // Every third move runs parallel to X (the raster fast path for ball tools).
      const double y = i % 3 == 0 && !moves.empty() ? moves.back().end.y : pos(rng);
      moves.push_back(mv(MoveKind::feed, pos(rng), y, z(rng)));
    }
    Move arc{MoveKind::arc_ccw, moves.back().end};
    arc.center = {2, 2, 0};
    arc.feed_mm_per_min = 600;
    arc.end.z = -0.7;
    moves.push_back(arc);
    auto options = small_stock(4.0, 0.1);
    options.threads = 3;
    auto r = dry_run(program(moves), tool, options);
    ASSERT_TRUE(r) << r.error().to_string();
    // Brute force per sample: the lowest swept height over every straight move (the arc as the
    // same chords the simulator uses is covered by comparing only the straight part below).
    auto straight_only = options;
    std::vector<Move> lines(moves.begin(), moves.end() - 1);
    auto rl = dry_run(program(lines), tool, straight_only);
    ASSERT_TRUE(rl);
    const Heightfield& s = rl->stock;
    Point3 start{};
    for (int row = 0; row < s.rows; row += 3)
      for (int col = 0; col < s.cols; col += 3) {
        double low = 0.0;
        Point3 p = start;
        for (const Move& m : lines) {
          low = std::min(low, swept_cutter_height(tool, p, m.end, s.x_mm(col), s.y_mm(row)));
          p = m.end;
        }
        low = std::max(low, -options.stock.thickness_mm);
        EXPECT_NEAR(s.at(row, col), low, 1e-5) << to_string(kind) << " at " << row << "," << col;
        // The arc only lowers the stock further.
        EXPECT_LE(r->stock.at(row, col), s.at(row, col) + 1e-6);
      }
  }
}

TEST(DryRun, ThreadCountDoesNotChangeTheResult) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> pos(0, 6), z(-1, 0.2);
  std::vector<Move> moves;
  for (int i = 0; i < 60; ++i)
    moves.push_back(
        mv(i % 9 == 0 ? MoveKind::rapid : MoveKind::feed, pos(rng), pos(rng), z(rng), 600, i + 1));
  auto one = small_stock();
  one.threads = 1;
  auto four = small_stock();
  four.threads = 4;
  auto a = dry_run(program(moves), make_tool(ToolKind::ball), one);
  auto b = dry_run(program(moves), make_tool(ToolKind::ball), four);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->stock, b->stock);
  EXPECT_EQ(a->rapid_into_material_count, b->rapid_into_material_count);
  ASSERT_EQ(a->warnings.size(), b->warnings.size());
  for (std::size_t i = 0; i < a->warnings.size(); ++i)
    EXPECT_EQ(a->warnings[i].source_line, b->warnings[i].source_line);
}

TEST(DryRun, RemovedVolumeOfAFlatPlungeIsTheSampledCylinder) {
  Tool flat = make_tool(ToolKind::flat);
  auto tp = program({mv(MoveKind::rapid, 3, 3, 1), mv(MoveKind::feed, 3, 3, -2, 100)});
  auto r = dry_run(tp, flat, small_stock());
  ASSERT_TRUE(r);
  std::size_t inside = 0;
  for (int row = 0; row < r->stock.rows; ++row)
    for (int col = 0; col < r->stock.cols; ++col)
      if (std::pow(r->stock.x_mm(col) - 3, 2) + std::pow(r->stock.y_mm(row) - 3, 2) <=
          1.5 * 1.5 + 1e-9)
        ++inside;  // rim included
  EXPECT_NEAR(r->removed_volume_mm3, inside * 2.0 * 0.01, 1e-6);
  // The sampled cylinder approaches pi r^2 h.
  EXPECT_NEAR(r->removed_volume_mm3, std::numbers::pi * 1.5 * 1.5 * 2.0, 0.3);
}

TEST(DryRun, WarnsAboutRapidsIntoMaterialDeepPlungesAndTravel) {
  auto tp = read_gcode(
      "G0 X1 Y1 Z2\n"    // 1
      "G1 Z-0.5 F100\n"  // 2 shallow plunge: fine
      "G1 X5 F600\n"     // 3
      "G0 Z2\n"          // 4 retract from the cut: fine
      "G0 X3 Y4\n"       // 5
      "G1 Z-2.5 F100\n"  // 6 plunge 2.5 mm: over the 1 mm limit
      "G0 X5 Y4\n"       // 7 rapid through the stock: crash
      "G0 Z2\n"          // 8
      "G0 X50\n");       // 9 outside the travel
  ASSERT_TRUE(tp) << tp.error().to_string();
  auto options = small_stock();
  options.check_travel = true;
  options.travel_min_mm = {-10, -10, -10};
  options.travel_max_mm = {20, 20, 10};
  auto r = dry_run(*tp, make_tool(ToolKind::ball), options);
  ASSERT_TRUE(r) << r.error().to_string();
  EXPECT_EQ(r->rapid_into_material_count, 1u);
  EXPECT_EQ(r->deep_plunge_count, 1u);
  EXPECT_EQ(r->outside_travel_count, 1u);
  ASSERT_EQ(r->warnings.size(), 3u);
  EXPECT_EQ(r->warnings[0].kind, WarningKind::deep_plunge);
  EXPECT_EQ(r->warnings[0].source_line, 6);
  EXPECT_NEAR(r->warnings[0].depth_mm, 2.5, 1e-6);
  EXPECT_EQ(r->warnings[1].kind, WarningKind::rapid_into_material);
  EXPECT_EQ(r->warnings[1].source_line, 7);
  EXPECT_NEAR(r->warnings[1].depth_mm, 2.5, 1e-3);
  EXPECT_EQ(r->warnings[2].kind, WarningKind::outside_travel);
  EXPECT_EQ(r->warnings[2].source_line, 9);
  EXPECT_NEAR(r->warnings[2].depth_mm, 30.0, 1e-9);
  EXPECT_GT(r->time.planned_s, r->time.feed_only_s);
}

TEST(DryRun, ComparesWithATarget) {
  const Tool ball = make_tool(ToolKind::ball);
  auto tp = program(
      {mv(MoveKind::rapid, -2, 3, 1), mv(MoveKind::feed, -2, 3, -1), mv(MoveKind::feed, 8, 3, -1)});
  auto first = dry_run(tp, ball, small_stock());
  ASSERT_TRUE(first);
  // Against itself: no gouge, nothing left, everything on target.
  Heightfield target = first->stock;
  auto same = dry_run(tp, ball, small_stock(), &target);
  ASSERT_TRUE(same && same->target);
  EXPECT_DOUBLE_EQ(same->target->max_gouge_mm, 0.0);
  EXPECT_DOUBLE_EQ(same->target->residual_max_mm, 0.0);
  EXPECT_DOUBLE_EQ(same->target->within_tolerance_share, 1.0);
  // A flat target at -0.5: the groove gouges 0.5 mm, the rest leaves 0.5 mm of stock.
  Heightfield flat_target = target;
  std::fill(flat_target.heights.begin(), flat_target.heights.end(), -0.5f);
  auto cmp = compare_to_target(first->stock, flat_target, 0.05);
  ASSERT_TRUE(cmp);
  EXPECT_NEAR(cmp->max_gouge_mm, 0.5, 1e-6);
  EXPECT_NEAR(cmp->max_gouge_at.y, 3.0, 1e-9);
  EXPECT_NEAR(cmp->residual_max_mm, 0.5, 1e-6);
  EXPECT_NEAR(cmp->residual_p95_mm, 0.5, 1e-6);
  EXPECT_GT(cmp->within_tolerance_share, 0.0);
  EXPECT_LT(cmp->within_tolerance_share, 0.2);
  EXPECT_EQ(cmp->samples, first->stock.size());
}

TEST(DryRun, FarAwayMovesAreHarmless) {
  auto tp = program({mv(MoveKind::rapid, 1e9, -1e9, 1), mv(MoveKind::feed, -1e9, 1e9, -1),
                     mv(MoveKind::feed, 3, 3, -1)});
  auto r = dry_run(tp, make_tool(ToolKind::ball), small_stock());
  ASSERT_TRUE(r) << r.error().to_string();
  EXPECT_GT(r->removed_volume_mm3, 0.0);
}

TEST(DryRun, RejectsBadOptions) {
  auto options = small_stock();
  options.stock.pitch_mm = 0;
  auto r = dry_run(program({}), make_tool(ToolKind::ball), options);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().field, "stock.pitch_mm");
  Tool bad = make_tool(ToolKind::ball);
  bad.diameter_mm = -1;
  EXPECT_FALSE(dry_run(program({}), bad, small_stock()));
  options = small_stock();
  options.stock.size_x_mm = 1e6;
  options.stock.size_y_mm = 1e6;
  EXPECT_EQ(dry_run(program({}), make_tool(ToolKind::ball), options).error().code,
            ErrorCode::too_large);
}

TEST(DryRunOutput, ErrorColoursAndMapLayout) {
  const auto green = error_colour(0.0, 0.05, 1.0);
  EXPECT_EQ(error_colour(0.04, 0.05, 1.0), green);
  EXPECT_EQ(error_colour(-0.04, 0.05, 1.0), green);
  const auto gouge = error_colour(-1.0, 0.05, 1.0), left = error_colour(1.0, 0.05, 1.0);
  EXPECT_GT(gouge[0], 150);  // red
  EXPECT_LT(gouge[2], 50);
  EXPECT_GT(left[2], 150);  // blue
  EXPECT_LT(left[0], 50);
  Heightfield carved(20, 30, 0.1, 0.0f), target(20, 30, 0.1, 0.0f);
  carved.at(0, 0) = -0.5f;   // a gouge at the lowest row: the picture's bottom-left pixel
  carved.at(19, 29) = 0.5f;  // stock left at the top-right
  auto img = error_map_image(carved, target, 0.05);
  ASSERT_TRUE(img) << img.error().to_string();
  EXPECT_EQ(img->cols, 240);  // widened for the legend
  EXPECT_GT(img->rows, 20);
  EXPECT_GT(img->at(19, 0)[0], 150);
  EXPECT_GT(img->at(0, 29)[2], 150);
  EXPECT_EQ(img->at(10, 10)[1], green[1]);
  const auto path = std::filesystem::temp_directory_path() / "basso_error_map_test.png";
  ASSERT_TRUE(write_png(*img, path.string()));
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 8u + 25u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(bytes.substr(bytes.size() - 8, 4), "IEND");
  std::filesystem::remove(path);
  EXPECT_EQ(write_png(*img, "/nonexistent/dir/x.png").error().code, ErrorCode::io_error);
}

TEST(DryRunOutput, JsonReportCarriesWarningsWithLines) {
  auto tp = read_gcode("G0 X3 Y3 Z1\nG1 Z-3 F100\nG0 X4\n");
  ASSERT_TRUE(tp);
  auto r = dry_run(*tp, make_tool(ToolKind::ball), small_stock());
  ASSERT_TRUE(r);
  const std::string json = dry_run_report_json(*r);
  EXPECT_NE(json.find("\"rapid_into_material\": 1"), std::string::npos) << json;
  EXPECT_NE(json.find("\"line\": 3"), std::string::npos);
  EXPECT_NE(json.find("\"planned\""), std::string::npos);
  EXPECT_NE(json.find("\"target\": null"), std::string::npos);
}

}  // namespace
}  // namespace basso::cam
