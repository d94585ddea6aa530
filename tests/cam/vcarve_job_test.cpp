// The vcarve strategy in the job spec: an SVG outline in the spec planned and checked by the dry
// run against z*, a relief's mask as the outline, the clearing tool as its own operation, and
// every vcarve problem reported with its field.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "basso/cam/job_spec.h"
#include "basso/cam/simulate/dry_run.h"

namespace basso::cam {
namespace {

ToolLibrary library() {
  auto lib = load_tool_library(std::string(BASSO_SOURCE_DIR) + "/config/tools.json");
  EXPECT_TRUE(lib) << lib.error().to_string();
  return lib ? *lib : ToolLibrary{};
}

TEST(VcarveJob, SvgOutlineInTheSpecCarvesTheExactTarget) {
  const char* spec = R"({"stock": {"width_mm": 30, "height_mm": 20, "thickness_mm": 10},
    "relief": {"x_mm": 5, "y_mm": 5},
    "operations": [{"strategy": "vcarve", "tool": "vbit90", "outline": "M0 0 h20 v-8 h-20 z"}]})";
  auto job = parse_job_spec(spec, library(), "job.json");
  ASSERT_TRUE(job) << job.error().to_string();
  ASSERT_TRUE(job->operations[0].outline);
  Heightfield relief(81, 201, 0.1, 0.0f);  // the outline's 20 x 8 mm footprint
  auto tp = plan_job(relief, *job);
  ASSERT_TRUE(tp) << tp.error().to_string();
  ASSERT_EQ(tp->operations.size(), 1u);
  // The outline sits at the relief's corner (5, 5): a 20 x 8 rectangle, carved 4 mm deep.
  DryRunOptions d;
  d.stock = {.size_x_mm = 30, .size_y_mm = 20, .thickness_mm = 10, .pitch_mm = 0.1};
  auto run = dry_run(*tp, d);
  ASSERT_TRUE(run) << run.error().to_string();
  const Heightfield& s = run->stock;
  double worst = 0, outside = 0;
  for (int r = 0; r < s.rows; ++r)
    for (int c = 0; c < s.cols; ++c) {
      const double x = s.x_mm(c), y = s.y_mm(r);
      const bool in = x > 5 && x < 25 && y > 5 && y < 13;
      const double dist = std::min({x - 5, 25 - x, y - 5, 13 - y});
      if (!in)
        outside = std::max(outside, -static_cast<double>(s.at(r, c)));
      else
        worst = std::max(worst, std::abs(s.at(r, c) + dist));  // tan 45° = 1
    }
  EXPECT_LE(worst, 0.1);  // max(0.02, pitch / tan(θ/2))
  EXPECT_LE(outside, 1e-6);
  EXPECT_NEAR(run->stock.at(90, 150), -4.0, 0.02);  // on the centreline y = 9
}

TEST(VcarveJob, MaskOutlineAndClearingToolOperation) {
  const char* spec = R"({"operations": [{"strategy": "vcarve", "tool": "vbit60", "max_depth_mm": 1,
    "clearing_tool": "flat3.175", "method": "vector"}]})";
  auto job = parse_job_spec(spec, library());
  ASSERT_TRUE(job) << job.error().to_string();
  Heightfield relief(151, 201, 0.1, -1.0f);
  relief.mask.assign(relief.size(), 0);
  for (int r = 20; r <= 80; ++r)
    for (int c = 20; c <= 130; ++c) relief.mask[relief.index(r, c)] = 1;
  auto tp = plan_job(relief, *job);
  ASSERT_TRUE(tp) << tp.error().to_string();
  ASSERT_EQ(tp->operations.size(), 2u);
  EXPECT_EQ(tp->operations[0].tool.name, "flat3.175");
  EXPECT_EQ(tp->operations[0].tool_number, 1);
  EXPECT_EQ(tp->operations[1].tool.name, "vbit60");
  EXPECT_EQ(tp->operations[1].tool_number, 2);
  double deepest = 0;
  for (const auto& op : tp->operations)
    for (const auto& m : op.moves) deepest = std::min(deepest, m.end.z);
  EXPECT_NEAR(deepest, -1.0, 1e-6);
}

TEST(VcarveJob, ProblemsNameTheirFields) {
  std::vector<Error> problems;
  const char* spec = R"({"operations": [
    {"strategy": "vcarve", "tool": "ball3", "outline": "M0 0 L10 0 L10 10", "clearing_tool": "ball6",
     "method": "spiral", "max_depth_mm": -1},
    {"strategy": "raster-x", "tool": "ball3", "outline": "M0 0 h1 v1 z"},
    {"strategy": "vcarve", "tool": "vbit60", "outline": "M0 0 L 5"}]})";
  auto job = parse_job_spec(spec, library(), "job.json", &problems);
  ASSERT_FALSE(job);
  const std::string all = job.error().message;
  for (const char* want :
       {"operations[0].tool vcarve needs a V-bit",
        "operations[0].outline the subpath starting at column 1 is open",
        "operations[0].clearing_tool must be a flat end mill",
        "operations[0].method 'spiral' is not one of", "operations[0].max_depth_mm must be >= 0",
        "operations[1].outline applies to the vcarve strategy only",
        "operations[2].outline column 9: expected a number after 'L'"})
    EXPECT_NE(all.find(want), std::string::npos) << want << "\n" << all;
}

TEST(VcarveJob, ReliefWithoutMaskOrOutlineIsAClearError) {
  auto job =
      parse_job_spec(R"({"operations": [{"strategy": "vcarve", "tool": "vbit60"}]})", library());
  ASSERT_TRUE(job);
  auto tp = plan_job(Heightfield(200, 200, 0.1, 0.0f), *job);
  ASSERT_FALSE(tp);
  EXPECT_NE(tp.error().message.find("mask"), std::string::npos);
  EXPECT_EQ(tp.error().field, "operations[0]");
}

}  // namespace
}  // namespace basso::cam
