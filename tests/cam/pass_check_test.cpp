// The raster passes' cheap exact proof (strategy/pass_check.h) against the brute-force swept scan
// (GougeChecker), and the scan over a move's gouging samples against the full scan of its raised
// versions: on random fields, smooth and photograph-like (noise at the sample scale), for every
// tool kind, with and without an allowance, under both border modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "basso/cam/cl/cl_map.h"
#include "basso/cam/cl/gouge_check.h"
#include "strategy/pass_check.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

using test::make_tool;
using test::random_relief;
using test::uniform_noise_relief;

TEST(PassCheck, LineClNeverProvesAMoveTheScanRejects) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(0, 1);
  int proved = 0, rejected = 0, trials = 0;
  for (const double noise : {0.0, 0.05, 0.5}) {
    const Heightfield field =
        uniform_noise_relief(40, 90, 21 + static_cast<unsigned>(noise * 100), noise);
    for (const ToolKind kind : {ToolKind::ball, ToolKind::flat, ToolKind::bull, ToolKind::vbit}) {
      for (const double d : {1.0, 3.0}) {
        for (const BorderMode border : {BorderMode::open_air, BorderMode::stock_top}) {
          const double allowance = u(rng) < 0.3 ? 0.2 : 0.0;
          const Tool tool = make_tool(kind, d);
          const ClMapOptions cl{.border = border, .stock_to_leave_mm = allowance, .threads = 1};
          const GougeChecker scan(field, tool, {.border = border, .stock_to_leave_mm = allowance});
          for (int line = 0; line < 6; ++line) {
            const int row = static_cast<int>(u(rng) * field.rows);
            auto row_cl = cutter_location_row(field, tool, row, cl);
            ASSERT_TRUE(row_cl.has_value()) << row_cl.error().to_string();
            // The line's samples first .. first + n - 1, as make_pass gives them.
            const int first = static_cast<int>(u(rng) * 30), n = 20 + static_cast<int>(u(rng) * 40);
            const detail::LineCl lcl{.cl = std::span<const float>(*row_cl).subspan(first, n),
                                     .first = first,
                                     .origin_x_mm = field.origin_x_mm,
                                     .pitch_mm = field.pitch_mm,
                                     .y_mm = field.y_mm(row)};
            const auto cl_at = [&](double x) {  // the CL polyline between the samples
              const double k = std::clamp((x - field.x_mm(first)) / field.pitch_mm, 0.0, n - 1.0);
              const int k0 = std::min(n - 2, static_cast<int>(k));
              return lcl.cl[k0] + (k - k0) * (lcl.cl[k0 + 1] - lcl.cl[k0]);
            };
            for (int m = 0; m < 40; ++m) {
              // Ends on samples or anywhere between them, a few um below to well above the CL.
              const auto x_of = [&] {
                const double k = u(rng) * (n - 1);
                return field.x_mm(first) + (m % 2 ? std::round(k) : k) * field.pitch_mm;
              };
              const double xa = x_of(), xb = m % 7 == 0 ? xa : x_of();
              const Point3 a{xa, lcl.y_mm, cl_at(xa) - 0.005 + 0.05 * u(rng)};
              const Point3 b{xb, lcl.y_mm, cl_at(xb) - 0.005 + 0.05 * u(rng)};
              const double gouge = scan.gouge_mm(a, b);
              ++trials;
              rejected += gouge > detail::kPassGougeTolMm;
              if (!lcl.proves_clear(a, b)) continue;
              ++proved;
              EXPECT_LE(gouge, detail::kPassGougeTolMm)
                  << tool.name << " d " << d << " noise " << noise << " row " << row << " from ("
                  << a.x << ", " << a.z << ") to (" << b.x << ", " << b.z << ")";
            }
          }
        }
      }
    }
  }
  // Both answers occur often: the property is not vacuous.
  EXPECT_GT(proved, trials / 10);
  EXPECT_GT(rejected, trials / 10);
}

TEST(PassCheck, LineClProvesNothingOffItsLineOrBeyondItsSamples) {
  const Heightfield field = random_relief(20, 40, 0.1, 3);
  const Tool tool = make_tool(ToolKind::ball, 3.0);
  auto row = cutter_location_row(field, tool, 10);
  ASSERT_TRUE(row.has_value());
  const detail::LineCl lcl{.cl = std::span<const float>(*row).subspan(5, 20),
                           .first = 5,
                           .origin_x_mm = field.origin_x_mm,
                           .pitch_mm = field.pitch_mm,
                           .y_mm = field.y_mm(10)};
  const double high = 100.0, x0 = field.x_mm(5), x1 = field.x_mm(24), y = lcl.y_mm;
  EXPECT_TRUE(lcl.proves_clear({x0, y, high}, {x1, y, high}));
  EXPECT_FALSE(lcl.proves_clear({x0, y + 1e-9, high}, {x1, y, high}));  // off the line
  EXPECT_FALSE(lcl.proves_clear({x0 - 0.01, y, high}, {x1, y, high}));  // before the first sample
  EXPECT_FALSE(lcl.proves_clear({x0, y, high}, {x1 + 0.01, y, high}));  // past the last
  EXPECT_FALSE(lcl.proves_clear({x0, y, -high}, {x1, y, high}));        // below the CL
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(lcl.proves_clear({nan, y, high}, {x1, y, high}));
  EXPECT_FALSE(lcl.proves_clear({x0, y, high}, {x1, y, nan}));
}

TEST(GougeChecker, GougingSamplesGiveTheScanOfEveryRaisedMove) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0, 1);
  int gouging = 0;
  for (const double noise : {0.0, 0.5}) {
    const Heightfield field = uniform_noise_relief(40, 70, 5, noise);
    for (const ToolKind kind : {ToolKind::ball, ToolKind::vbit, ToolKind::flat}) {
      for (const BorderMode border : {BorderMode::open_air, BorderMode::stock_top}) {
        const Tool tool = make_tool(kind, 3.0);
        const GougeChecker check(field, tool, {.border = border});
        for (int trial = 0; trial < 30; ++trial) {
          const int row = static_cast<int>(u(rng) * field.rows);
          const double y = field.y_mm(row), y1 = trial % 5 == 4 ? y + 0.7 * u(rng) : y;
          const double x0 = field.origin_x_mm + 6.9 * u(rng), x1 = field.origin_x_mm + 6.9 * u(rng);
          const Point3 a{x0, y, -3.0 + 3.0 * u(rng)}, b{x1, y1, -3.0 + 3.0 * u(rng)};
          const auto samples = check.gouging_samples(a, b);
          gouging += !samples.empty();
          EXPECT_EQ(check.gouge_on_mm(a, b, false, samples), check.gouge_mm(a, b));
          for (int lift = 0; lift < 6; ++lift) {  // one end, the other, or both raised
            const double t = 0.5 * u(rng);
            const Point3 a2{a.x, a.y, a.z + (lift % 3 != 1 ? t : 0.0)};
            const Point3 b2{b.x, b.y, b.z + (lift % 3 != 0 ? t : 0.0)};
            EXPECT_NEAR(check.gouge_on_mm(a2, b2, false, samples), check.gouge_mm(a2, b2), 1e-12)
                << tool.name << " trial " << trial << " lift " << lift;
            EXPECT_NEAR(check.gouge_on_mm(a2, b2, true, samples),
                        check.gouge_between_clear_ends_mm(a2, b2), 1e-12)
                << tool.name << " trial " << trial << " lift " << lift;
          }
        }
      }
    }
  }
  EXPECT_GT(gouging, 50);
}

}  // namespace
}  // namespace basso::cam
