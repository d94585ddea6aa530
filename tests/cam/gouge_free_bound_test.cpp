// The free-minimum decision of GougeChecker (a ball moving along X: clear_between_clear_ends)
// and its ball-along-X scan against a brute-force scan of every lattice
// point, on photograph-like fields, with both borders and an allowance; and the AVX2 helpers
// against their one-at-a-time versions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "basso/cam/cl/cl_map.h"
#include "basso/cam/cl/gouge_check.h"
#include "cl/ball_free_bound.h"
#include "cl/ball_row_filter.h"
#include "simulate/swept_cutter.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

using test::make_tool;
using test::uniform_noise_relief;

// Every lattice point within reach (outside the field too under stock_top), its swept height
// from the full kernel without any bound: the samples the move cuts and the deepest cut.
struct Brute {
  double gouge = 0.0;
  std::set<std::pair<int, int>> cut;
};
Brute brute_scan(const Heightfield& f, const Tool& tool, const GougeCheckOptions& o,
                 const Point3& a, const Point3& b) {
  const detail::CutterShape shape(tool);
  const detail::SegmentSweep sweep(shape, a, b);
  const int pad = static_cast<int>((shape.radius + 1.0) / f.pitch_mm) + 3;  // moves reach 0.5 out
  Brute out;
  for (int r = -pad; r < f.rows + pad; ++r)
    for (int c = -pad; c < f.cols + pad; ++c) {
      const bool in = r >= 0 && r < f.rows && c >= 0 && c < f.cols;
      if (!in && o.border != BorderMode::stock_top) continue;
      const double fq = (in ? f.at(r, c) : 0.0) + o.stock_to_leave_mm;
      const double x = f.x_mm(c), y = f.y_mm(r);
      const double z = sweep.height(sweep.along(x, y), sweep.across(x, y));
      if (z < fq) out.gouge = std::max(out.gouge, fq - z), out.cut.insert({r, c});
    }
  return out;
}

struct Setup {
  Heightfield field;
  Tool tool;
  GougeCheckOptions options;
};
std::vector<Setup> setups() {
  std::vector<Setup> out;
  unsigned seed = 40;
  for (const double noise : {0.0, 0.4})
    for (const double d : {1.0, 3.0, 6.0})
      for (const BorderMode border : {BorderMode::open_air, BorderMode::stock_top})
        for (const double allowance : {0.0, 0.2})
          out.push_back({uniform_noise_relief(48, 90, ++seed, noise),
                         make_tool(ToolKind::ball, d),
                         {.border = border, .stock_to_leave_mm = allowance}});
  return out;
}

// Raster moves between two CL positions of a lattice row (the contract of both decisions: ends
// gouge-free), at the CL or up to 20 um above: the decisions equal the brute force's and the
// scan's at two tolerances, both outcomes occur.
TEST(GougeFreeBound, ClearBetweenClearEndsDecidesAsTheBruteForceScan) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  int clear = 0, cut = 0;
  for (const auto& [field, tool, options] : setups()) {
    const GougeChecker check(field, tool, options);
    const ClMapOptions cl_options{.border = options.border,
                                  .stock_to_leave_mm = options.stock_to_leave_mm};
    for (int trial = 0; trial < 25; ++trial) {
      const int row = static_cast<int>(u(rng) * field.rows);
      const auto cl = cutter_location_row(field, tool, row, cl_options);
      ASSERT_TRUE(cl.has_value());
      const int c0 = static_cast<int>(u(rng) * (field.cols - 1));
      const int span = 1 + static_cast<int>(u(rng) * (trial % 3 == 0 ? 60 : 6));
      const int c1 = std::min(field.cols - 1, c0 + span);
      const auto lift = [&] { return trial % 4 == 0 ? 0.0 : 0.02 * u(rng); };
      const Point3 a{field.x_mm(c0), field.y_mm(row), (*cl)[c0] + lift()};
      const Point3 b{field.x_mm(c1), field.y_mm(row), (*cl)[c1] + lift()};
      // The ends' own cut (the CL's float rounding): what the contract leaves to the tolerance.
      const double ends = std::max(brute_scan(field, tool, options, a, a).gouge,
                                   brute_scan(field, tool, options, b, b).gouge);
      ASSERT_LE(ends, 3e-7);
      for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, a}}) {
        const double brute = brute_scan(field, tool, options, p, q).gouge;
        for (const double tol : {3e-7, 5e-3}) {
          const bool decided = check.clear_between_clear_ends(p, q, tol);
          EXPECT_EQ(decided, check.gouge_between_clear_ends_mm(p, q) <= tol)
              << tool.name << " trial " << trial << " brute " << brute << " tol " << tol;
          if (decided)
            EXPECT_LE(brute, tol + ends) << tool.name << " trial " << trial;
          else
            EXPECT_GT(brute, tol) << tool.name << " trial " << trial;
        }
        (brute <= 3e-7 ? clear : cut) += 1;
      }
    }
  }
  EXPECT_GT(clear, 100);
  EXPECT_GT(cut, 100);
}

// Any move along X (short and long, on a lattice row or between rows, any heights): the value and
// the cut samples of the scan are the brute force's.
TEST(GougeFreeBound, BallAlongXScanEqualsTheBruteForceScan) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int gouging = 0;
  for (const auto& [field, tool, options] : setups()) {
    const GougeChecker check(field, tool, options);
    for (int trial = 0; trial < 12; ++trial) {
      const double y = trial % 3 == 2 ? field.y_mm(0) + u(rng) * 4.7
                                      : field.y_mm(static_cast<int>(u(rng) * field.rows));
      const double x0 = field.origin_x_mm + 8.9 * u(rng);
      const double x1 = std::clamp(x0 + (u(rng) - 0.5) * (trial % 2 ? 8.0 : 0.6),
                                   field.origin_x_mm - 0.5, field.origin_x_mm + 9.4);
      const Point3 a{x0, y, -2.0 + 2.2 * u(rng)}, b{x1, y, -2.0 + 2.2 * u(rng)};
      const Brute brute = brute_scan(field, tool, options, a, b);
      EXPECT_NEAR(check.gouge_mm(a, b), brute.gouge, 1e-12) << tool.name << " trial " << trial;
      const auto samples = check.gouging_samples(a, b);
      std::set<std::pair<int, int>> got;
      for (const auto& [r, c] : samples) got.insert({r, c});
      std::vector<std::pair<int, int>> only_got, only_brute;
      std::set_difference(got.begin(), got.end(), brute.cut.begin(), brute.cut.end(),
                          std::back_inserter(only_got));
      std::set_difference(brute.cut.begin(), brute.cut.end(), got.begin(), got.end(),
                          std::back_inserter(only_brute));
      EXPECT_TRUE(only_got.empty() && only_brute.empty())
          << tool.name << " trial " << trial << " only scan " << only_got.size() << " first "
          << (only_got.empty() ? -99 : only_got[0].first) << ","
          << (only_got.empty() ? -99 : only_got[0].second) << " only brute " << only_brute.size()
          << " first " << (only_brute.empty() ? -99 : only_brute[0].first) << ","
          << (only_brute.empty() ? -99 : only_brute[0].second) << " a " << a.x << "," << a.y << ","
          << a.z << " b " << b.x << "," << b.z << " border " << static_cast<int>(options.border);
      gouging += brute.gouge > 1e-3;
    }
  }
  EXPECT_GT(gouging, 40);
}

TEST(GougeFreeBound, VectorHelpersEqualTheirScalarVersions) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(0, 1);
  const Heightfield field = uniform_noise_relief(8, 64, 9, 0.4);
  for (int trial = 0; trial < 2000; ++trial) {
    const int k0 = static_cast<int>(u(rng) * 30), n = 1 + static_cast<int>(u(rng) * 32);
    const float* row = &field.heights[field.index(trial % 8, 0)];
    const detail::BallRowFilter filter{.stock = trial % 2 ? 0.1 : 0.0,
                                       .floor = -2.0 + 2.0 * u(rng),
                                       .origin_x = field.origin_x_mm,
                                       .pitch = field.pitch_mm,
                                       .x0 = 6.4 * u(rng),
                                       .ux = trial % 3 ? 1.0 : -1.0,
                                       .z_line = -2.0 + 2.0 * u(rng),
                                       .slope = u(rng) - 0.5,
                                       .lo_a = -1.0 * u(rng),
                                       .hi_a = 6.0 * u(rng)};
    EXPECT_EQ(detail::ball_row_candidates(filter, row, k0, std::min(n, 64 - k0)),
              detail::ball_row_candidates_scalar(filter, row, k0, std::min(n, 64 - k0)));
    std::vector<const float*> rows;
    std::vector<double> k_rho, lo, hi;
    for (int j = 0; j < 8; ++j) {
      rows.push_back(&field.heights[field.index(j, 0)]);
      k_rho.push_back(1.5 * u(rng));
      lo.push_back(-u(rng)), hi.push_back(3.0 * u(rng));
    }
    const detail::FreeBoundColumns bound{.rows = rows.data(),
                                         .k_rho = k_rho.data(),
                                         .t_lo = trial % 2 ? lo.data() : nullptr,
                                         .t_hi = trial % 2 ? hi.data() : nullptr,
                                         .n_rows = 8,
                                         .origin_x = field.origin_x_mm,
                                         .pitch = field.pitch_mm,
                                         .x0 = 6.4 * u(rng),
                                         .ux = trial % 3 ? 1.0 : -1.0,
                                         .z0 = -1.0 + 2.0 * u(rng),
                                         .slope = u(rng) - 0.5,
                                         .lift = 1.5 * u(rng)};
    const int c1 = std::min(63, k0 + n);
    const auto vec = detail::free_bound_miss(bound, k0, c1);
    const auto one = detail::free_bound_miss_scalar(bound, k0, c1);
    EXPECT_EQ(vec.col, one.col) << trial;
    EXPECT_EQ(vec.row, one.row) << trial;
  }
}

}  // namespace
}  // namespace basso::cam
