// Links of the Z-level strategies (issue 13): roughing and waterline stay down or lift over a gap
// wherever the exact swept test allows, so a retract to safe Z is left only for hops longer than
// the lifted-link reach; every move stays gouge-free by that test; the moves do not depend on the
// thread count; and order_sections' squared-distance pruning chooses exactly what hypot alone
// chooses.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/strategy/linking.h"
#include "basso/cam/strategy/roughing.h"
#include "basso/cam/strategy/waterline.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

using test::make_tool;

// A random relief with pixel noise, as a photograph used as a depth map: many small islands at
// every level.
Heightfield noisy_relief(int rows, int cols, unsigned seed) {
  Heightfield f = test::random_relief(rows, cols, 0.1, seed, 3.0);
  std::mt19937 rng(seed + 7);
  std::uniform_real_distribution<float> noise(-0.6f, 0.0f);
  for (float& z : f.heights) z = std::max(-3.0f, z + noise(rng));
  return f;
}

double max_gouge_mm(const Heightfield& f, const Tool& t, const GougeCheckOptions& o,
                    const Operation& op) {
  const GougeChecker check(f, t, o);
  double worst = 0.0;
  for (std::size_t i = 1; i < op.moves.size(); ++i)
    worst = std::max(worst, check.gouge_mm(op.moves[i - 1].end, op.moves[i].end));
  return worst;
}

// Every retract to safe Z between two sections (rapid up from below safe Z, rapid across, down):
// the XY length of its hop. A lifted link at safe Z - approach clearance always passes the exact
// test (it is above the stock, and its vertical parts rise from gouge-free positions), so every
// hop shorter than the lifted-link reach must have been linked at depth or lifted.
std::vector<double> retract_hops(const Operation& op, double safe_z) {
  std::vector<double> hops;
  for (std::size_t i = 1; i + 1 < op.moves.size(); ++i) {
    const Move& up = op.moves[i];
    if (up.kind != MoveKind::rapid || std::abs(up.end.z - safe_z) > 1e-9) continue;
    if (op.moves[i - 1].end.z >= safe_z - 1e-9) continue;  // not from below
    const Move& across = op.moves[i + 1];
    if (across.kind != MoveKind::rapid || std::abs(across.end.z - safe_z) > 1e-9) continue;
    hops.push_back(std::hypot(across.end.x - up.end.x, across.end.y - up.end.y));
  }
  return hops;
}

// Lifted links: feed moves that climb (up from the end of a section to the link's height).
int lifted_links(const Operation& op) {
  int n = 0;
  for (std::size_t i = 1; i < op.moves.size(); ++i)
    n += op.moves[i].kind == MoveKind::feed && op.moves[i].end.z > op.moves[i - 1].end.z + 1e-9 &&
         std::abs(op.moves[i].end.x - op.moves[i - 1].end.x) < 1e-12 &&
         std::abs(op.moves[i].end.y - op.moves[i - 1].end.y) < 1e-12;
  return n;
}

TEST(LevelLinks, RoughingRetractsOnlyBeyondTheLiftedLinkReachAndNeverGouges) {
  const Heightfield f = noisy_relief(120, 150, 3);
  int lifted = 0;
  for (const Tool& t : {make_tool(ToolKind::flat, 3.0), make_tool(ToolKind::ball, 3.0)}) {
    for (BorderMode border : {BorderMode::open_air, BorderMode::stock_top}) {
      RoughingOptions o{.stepdown_mm = 1.0, .stepover_mm = 0.5, .border = border};
      auto op = rough_z_level(f, t, o);
      ASSERT_TRUE(op) << op.error().to_string();
      EXPECT_LE(
          max_gouge_mm(f, t, {.border = border, .stock_to_leave_mm = o.stock_to_leave_mm}, *op),
          1e-6);
      const double reach = std::max(2.0 * t.diameter_mm, kLiftedLinkReachMm);
      for (double hop : retract_hops(*op, o.safe_z_mm)) EXPECT_GT(hop, reach - 1e-9);
      lifted += lifted_links(*op);
    }
  }
  EXPECT_GT(lifted, 5);  // islands of the noisy levels, linked over the gaps between them
}

TEST(LevelLinks, WaterlineRetractsOnlyBeyondTheLiftedLinkReach) {
  const Heightfield f = noisy_relief(100, 120, 4);
  const Tool t = make_tool(ToolKind::ball, 3.0);
  WaterlineOptions o{.stepdown_mm = 0.5};
  auto op = waterline_finish(f, t, o);
  ASSERT_TRUE(op) << op.error().to_string();
  EXPECT_LE(max_gouge_mm(f, t, {}, *op), 1e-6);
  for (double hop : retract_hops(*op, o.safe_z_mm))
    EXPECT_GT(hop, std::max(2.0 * t.diameter_mm, kLiftedLinkReachMm) - 1e-9);
  EXPECT_GT(lifted_links(*op), 10);
}

TEST(LevelLinks, ThreadCountDoesNotChangeRoughingOrWaterline) {
  const Heightfield f = noisy_relief(90, 110, 5);
  const Tool flat = make_tool(ToolKind::flat, 3.0), ball = make_tool(ToolKind::ball, 3.0);
  std::vector<std::vector<Move>> rough, water;
  for (const int threads : {1, 2, 3, 0}) {
    auto r = rough_z_level(f, flat, {.stepdown_mm = 1.0, .stepover_mm = 0.5, .threads = threads});
    auto w = waterline_finish(f, ball, {.stepdown_mm = 0.5, .threads = threads});
    ASSERT_TRUE(r && w);
    rough.push_back(r->moves);
    water.push_back(w->moves);
  }
  for (std::size_t k = 1; k < rough.size(); ++k) {
    EXPECT_EQ(rough[k], rough[0]) << "roughing, run " << k;
    EXPECT_EQ(water[k], water[0]) << "waterline, run " << k;
  }
}

// order_sections as it was before the pruning: every distance by hypot.
void order_by_hypot(std::vector<Section>& sections, Point3 at) {
  std::vector<Section> out;
  std::vector<bool> used(sections.size(), false);
  for (std::size_t n = 0; n < sections.size(); ++n) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t bi = 0, bk = 0;
    bool rev = false;
    for (std::size_t i = 0; i < sections.size(); ++i) {
      if (used[i]) continue;
      const auto& p = sections[i].points;
      const auto d = [&](const Point3& q) { return std::hypot(at.x - q.x, at.y - q.y); };
      if (sections[i].closed) {
        for (std::size_t k = 0; k + 1 < p.size(); ++k)
          if (d(p[k]) < best) best = d(p[k]), bi = i, bk = k, rev = false;
        continue;
      }
      if (d(p.front()) < best) best = d(p.front()), bi = i, bk = 0, rev = false;
      if (sections[i].reversible && d(p.back()) < best) best = d(p.back()), bi = i, rev = true;
    }
    used[bi] = true;
    Section s = sections[bi];
    if (rev) reverse_section(s);
    if (s.closed && bk > 0) {
      std::vector<Point3> r(s.points.begin() + static_cast<std::ptrdiff_t>(bk), s.points.end() - 1);
      r.insert(r.end(), s.points.begin(), s.points.begin() + static_cast<std::ptrdiff_t>(bk) + 1);
      s.points = r;
    }
    at = s.points.back();
    out.push_back(s);
  }
  sections = out;
}

TEST(LevelLinks, OrderSectionsChoosesWhatHypotAloneChooses) {
  std::mt19937 rng(9);
  // Points on a coarse lattice: many exact ties in distance, which the pruning must not break.
  std::uniform_int_distribution<int> lattice(0, 12);
  std::uniform_int_distribution<int> kind(0, 2);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Section> sections;
    for (int i = 0; i < 40; ++i) {
      Section s;
      const auto p = [&] { return Point3{0.1 * lattice(rng), 0.1 * lattice(rng), -1.0}; };
      const int k = kind(rng);
      s.points = {p(), p(), p()};
      if (k == 2) {
        s.points.push_back(s.points.front());
        s.closed = true;
        s.reversible = false;
      }
      s.reversible = k == 0;
      sections.push_back(s);
    }
    auto mine = sections, reference = sections;
    order_sections(mine, {0.3, 0.3, 5.0});
    order_by_hypot(reference, {0.3, 0.3, 5.0});
    ASSERT_EQ(mine.size(), reference.size());
    for (std::size_t i = 0; i < mine.size(); ++i)
      ASSERT_EQ(mine[i].points, reference[i].points) << "trial " << trial << " section " << i;
  }
}

}  // namespace
}  // namespace basso::cam
