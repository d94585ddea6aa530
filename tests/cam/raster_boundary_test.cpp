// Raster machining boundary (issue #3, Vectric's "machining limit boundary"): with `relief`, passes
// cut only where the cutter reaches the relief's mask, the part is cut as with `stock`, nothing
// gouges, and the background is left alone.
#include <gtest/gtest.h>

#include <cmath>

#include "basso/cam/job_spec.h"
#include "basso/cam/simulate/dry_run.h"
#include "basso/cam/strategy/raster.h"
#include "basso/cam/toolpath_summary.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

using test::make_tool;

// A dome (radius 1.5 mm) and a square boss in a masked-out background at -3 mm.
Heightfield masked_part() {
  Heightfield f(90, 140, 0.1, -3.0f);
  f.mask.assign(f.size(), 0);
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.cols; ++c) {
      const double dx = f.x_mm(c) - 3.0, dy = f.y_mm(r) - 4.5;
      const double d2 = dx * dx + dy * dy;
      const bool dome = d2 <= 1.5 * 1.5, boss = c >= 90 && c <= 110 && r >= 30 && r <= 60;
      if (dome) f.at(r, c) = static_cast<float>(-3.0 + std::sqrt(1.5 * 1.5 - d2));
      if (boss) f.at(r, c) = -1.5f;
      if (dome || boss) f.mask[f.index(r, c)] = 1;
    }
  return f;
}

double distance_to_part_mm(const Heightfield& f, double x, double y) {
  double best = 1e9;
  for (int r = 0; r < f.rows; ++r)
    for (int c = 0; c < f.cols; ++c)
      if (f.mask[f.index(r, c)]) best = std::min(best, std::hypot(f.x_mm(c) - x, f.y_mm(r) - y));
  return best;
}

Result<DryRunReport> carve(const Heightfield& f, const Tool& tool, const Operation& op) {
  Toolpath tp;
  tp.operations.push_back(op);
  DryRunOptions d;
  d.stock.thickness_mm = 10;
  d.start = {f.origin_x_mm, f.origin_y_mm, 5.0};
  d.threads = 2;
  return dry_run(tp, tool, d, &f);
}

TEST(RasterBoundary, ReliefCutsOnlyNearThePartAndCutsThePartAsStockDoes) {
  const Heightfield f = masked_part();
  const Tool ball = make_tool(ToolKind::ball, 1.0);
  for (const RasterAxis axis : {RasterAxis::x, RasterAxis::y}) {
    RasterOptions o;
    o.axis = axis;
    o.stepover_mm = 0.3;
    o.threads = 2;
    auto everywhere = raster_finish(f, ball, o);
    o.boundary = MachiningBoundary::relief;
    auto limited = raster_finish(f, ball, o);
    ASSERT_TRUE(everywhere && limited);
    // Every cutting point reaches the part, up to the one-sample widening of a run and the
    // through-cut of gaps shorter than the diameter.
    for (const Move& m : limited->moves) {
      if (m.kind != MoveKind::feed || m.end.z >= 0) continue;
      EXPECT_LE(distance_to_part_mm(f, m.end.x, m.end.y), 0.5 + 0.5 + 0.1 + 1e-9)
          << to_string(axis) << " at " << m.end.x << ", " << m.end.y;
    }
    // Much less cutting (the background is most of the field).
    const auto s_all = summarize(Toolpath{.operations = {*everywhere}});
    const auto s_part = summarize(Toolpath{.operations = {*limited}});
    EXPECT_LT(s_part.cutting_length_mm, 0.6 * s_all.cutting_length_mm) << to_string(axis);
    // The part is carved as the unlimited raster carves it (within the chord tolerance), with no
    // gouge anywhere.
    auto a = carve(f, ball, *everywhere), b = carve(f, ball, *limited);
    ASSERT_TRUE(a && b);
    EXPECT_LE(b->target->max_gouge_mm, 1e-6);
    double worst = 0;
    for (int r = 0; r < f.rows; ++r)
      for (int c = 0; c < f.cols; ++c)
        if (f.mask[f.index(r, c)])
          worst = std::max<double>(worst, std::abs(a->stock.at(r, c) - b->stock.at(r, c)));
    EXPECT_LE(worst, 0.0101) << to_string(axis);
  }
}

TEST(RasterBoundary, WithoutAMaskReliefIsStock) {
  Heightfield f = masked_part();
  f.mask.clear();
  const Tool ball = make_tool(ToolKind::ball, 1.0);
  RasterOptions o;
  o.stepover_mm = 0.4;
  auto a = raster_finish(f, ball, o);
  o.boundary = MachiningBoundary::relief;
  auto b = raster_finish(f, ball, o);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->moves, b->moves);
}

TEST(RasterBoundary, JobSpecField) {
  auto lib = load_tool_library(std::string(BASSO_SOURCE_DIR) + "/config/tools.json");
  ASSERT_TRUE(lib);
  auto ok = parse_job_spec(
      R"({"operations": [{"strategy": "raster-x", "tool": "ball3", "boundary": "relief"}]})", *lib);
  ASSERT_TRUE(ok) << ok.error().to_string();
  EXPECT_EQ(ok->operations[0].boundary, MachiningBoundary::relief);
  std::vector<Error> problems;
  auto bad = parse_job_spec(
      R"({"operations": [{"strategy": "raster-x", "tool": "ball3", "boundary": "part"},
                                              {"strategy": "rough", "tool": "flat6", "boundary": "relief"}]})",
      *lib, "job.json", &problems);
  ASSERT_FALSE(bad);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].field, "operations[0].boundary");
  EXPECT_EQ(problems[1].field, "operations[1].boundary");
  EXPECT_NE(problems[1].message.find("raster"), std::string::npos) << problems[1].message;
}

}  // namespace
}  // namespace basso::cam
