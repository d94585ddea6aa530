// Job spec: parsing, every problem listed at once, impossible jobs, planning with work origins.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "basso/cam/job_spec.h"
#include "basso/cam/toolpath_summary.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

ToolLibrary library() {
  auto lib = load_tool_library(std::string(BASSO_SOURCE_DIR) + "/config/tools.json");
  EXPECT_TRUE(lib) << lib.error().to_string();
  return lib ? *lib : ToolLibrary{};
}

const char* kFullJob = R"({
  "stock": {"width_mm": 20, "height_mm": 20, "thickness_mm": 12},
  "relief": {"x_mm": 1, "y_mm": 1, "top_offset_mm": 0},
  "origin": {"xy": "lower_left", "z": "stock_top"},
  "dialect": "linuxcnc",
  "safe_z_mm": 4,
  "tolerance_mm": 0.01,
  "operations": [
    {"name": "rough", "strategy": "rough", "tool": "flat3.175", "stepdown_mm": 1.5,
     "stepover_mm": 1.2, "stock_to_leave_mm": 0.3, "entry": "ramp", "ramp_angle_deg": 4,
     "pattern": "offset"},
    {"strategy": "raster-x", "tool": "ball3", "stepover_mm": 0.5, "feed_mm_per_min": 1200},
    {"strategy": "waterline", "tool": {"name": "ball1", "kind": "ball", "diameter_mm": 1.0,
                                       "feed_mm_per_min": 900, "plunge_mm_per_min": 300,
                                       "spindle_rpm": 24000}, "stepdown_mm": 0.75, "cut": "conventional"}
  ]
})";

TEST(JobSpec, ParsesTheFullExample) {
  auto job = parse_job_spec(kFullJob, library(), "job.json");
  ASSERT_TRUE(job) << job.error().to_string();
  EXPECT_EQ(job->stock_width_mm, 20);
  EXPECT_EQ(job->stock_thickness_mm, 12);
  EXPECT_EQ(job->relief_x_mm, 1);
  EXPECT_EQ(job->dialect, GcodeDialect::linuxcnc);
  ASSERT_EQ(job->operations.size(), 3u);
  EXPECT_EQ(job->operations[0].strategy, Strategy::rough);
  EXPECT_EQ(job->operations[0].tool.name, "flat3.175");
  EXPECT_EQ(job->operations[0].entry, RoughEntry::ramp);
  EXPECT_TRUE(job->operations[0].offset_loops);
  EXPECT_EQ(job->operations[1].name, "raster-x ball3");
  EXPECT_EQ(job->operations[1].tool.feed_mm_per_min, 1200);   // override
  EXPECT_EQ(job->operations[1].tool.plunge_mm_per_min, 400);  // library default
  EXPECT_EQ(job->operations[2].tool.name, "ball1");
  EXPECT_EQ(job->operations[2].cut, CutDirection::conventional);
}

TEST(JobSpec, ListsEveryProblemAtOnce) {
  const char* bad = R"({
    "stock": {"width_mm": -5, "thickness_mm": "thick"},
    "dialect": "fanuc",
    "colour": "blue",
    "origin": {"xy": "middle", "z": "table"},
    "operations": [
      {"strategy": "raster-x", "tool": "ball3", "stepover_mm": 0},
      {"strategy": "raster-x", "tool": "ball3", "stepover_mm": -1, "cut": "sideways"},
      {"strategy": "spiral", "tool": "nonexistent"},
      {"strategy": "rough", "tool": {"kind": "flat", "diameter_mm": 0}, "stepdown_mm": 0},
      {"tool": "ball3", "feed_mm_per_min": 0}
    ]
  })";
  std::vector<Error> problems;
  auto job = parse_job_spec(bad, library(), "bad.json", &problems);
  ASSERT_FALSE(job);
  EXPECT_EQ(job.error().code, ErrorCode::invalid_spec);
  EXPECT_EQ(job.error().file, "bad.json");
  const std::string& msg = job.error().message;
  for (const char* line :
       {"stock.width_mm must be > 0", "stock.thickness_mm must be a number",
        "dialect 'fanuc' is not one of grbl, linuxcnc", "colour is not a known field",
        "origin.xy 'middle' is not one of", "origin.z 'table' needs stock.thickness_mm",
        "operations[0].stepover_mm must be > 0", "operations[1].stepover_mm must be > 0",
        "operations[1].cut 'sideways'", "operations[2].strategy 'spiral'",
        "operations[2].tool 'nonexistent' is not in the tool library (",
        "operations[3].tool.diameter_mm", "operations[3].stepdown_mm must be > 0",
        "operations[4].strategy is required", "operations[4].feed_mm_per_min must be > 0"})
    EXPECT_NE(msg.find(line), std::string::npos) << "missing: " << line << "\n" << msg;
  EXPECT_GE(problems.size(), 15u);
  EXPECT_TRUE(std::any_of(problems.begin(), problems.end(),
                          [](const Error& e) { return e.field == "operations[0].stepover_mm"; }));
}

TEST(JobSpec, RejectsNonJsonAndEmptyOperations) {
  auto lib = library();
  auto bad = parse_job_spec("{", lib, "x.json");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::parse_error);
  auto none = parse_job_spec(R"({"operations": []})", lib);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("operations must be a non-empty array"), std::string::npos);
}

TEST(JobSpec, ImpossibleJobsAreClearErrors) {
  auto lib = library();
  // Tool wider than the stock is known from the spec alone.
  auto wide = parse_job_spec(R"({"stock": {"width_mm": 5, "height_mm": 40},
      "operations": [{"strategy": "raster-x", "tool": "flat6"}]})",
                             lib);
  ASSERT_FALSE(wide);
  EXPECT_NE(wide.error().message.find("operations[0].tool is wider (6 mm) than the stock (5 mm)"),
            std::string::npos)
      << wide.error().message;
  // Deeper than the stock and than the flutes: needs the relief.
  auto job = parse_job_spec(R"({"stock": {"width_mm": 30, "height_mm": 30, "thickness_mm": 5},
      "operations": [{"strategy": "raster-x", "tool": "ball3"}]})",
                            lib);
  ASSERT_TRUE(job) << job.error().to_string();
  Heightfield deep(50, 50, 0.2, -14.0f);
  auto plan = plan_job(deep, *job);
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().code, ErrorCode::impossible_job);
  EXPECT_NE(plan.error().message.find(
                "stock.thickness_mm the relief is 14 mm deep, deeper than the stock (5 mm)"),
            std::string::npos)
      << plan.error().message;
  EXPECT_NE(plan.error().message.find(
                "operations[0].tool cuts 14 mm deep but its flute_length_mm is 12 mm"),
            std::string::npos)
      << plan.error().message;
  // A relief that does not fit its stock.
  Heightfield big(400, 50, 0.2, -1.0f);
  auto fit = plan_job(big, *job);
  ASSERT_FALSE(fit);
  EXPECT_NE(fit.error().message.find("relief.y_mm"), std::string::npos) << fit.error().message;
}

TEST(JobSpec, PlansEveryOperationWithToolNumbersAndNoGouge) {
  auto job = parse_job_spec(kFullJob, library());
  ASSERT_TRUE(job) << job.error().to_string();
  const Heightfield relief = test::random_relief(60, 80, 0.2, 4, 3.0);  // 11.8 x 15.8 mm
  std::vector<double> fractions;
  auto tp = plan_job(relief, *job, [&](double f, std::size_t) { fractions.push_back(f); });
  ASSERT_TRUE(tp) << tp.error().to_string();
  ASSERT_EQ(tp->operations.size(), 3u);
  EXPECT_EQ(tp->operations[0].tool_number, 1);
  EXPECT_EQ(tp->operations[1].tool_number, 2);
  EXPECT_EQ(tp->operations[2].tool_number, 3);
  EXPECT_EQ(tp->operations[2].spindle_rpm, 24000);
  ASSERT_FALSE(fractions.empty());
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  // The finishing raster does not gouge the relief placed at (1, 1) in the stock; the stock is
  // larger than the relief, so its border is the stock top.
  Heightfield placed = relief;
  placed.origin_x_mm = 1, placed.origin_y_mm = 1;
  const auto brute = test::brute_map(placed, job->operations[1].tool, BorderMode::stock_top);
  EXPECT_GE(test::lowest_clearance(brute.cl, tp->operations[1]), -1e-6);
  const auto s = summarize(*tp);
  EXPECT_EQ(s.operations, 3u);
  EXPECT_GT(s.cutting_length_mm, 100);
  EXPECT_GT(s.feed_time_s, 0);
  EXPECT_GE(s.min.x, 1 - 1e-9);  // paths stay over the relief
  EXPECT_LE(s.max.z, 4 + 1e-9);  // safe Z
}

TEST(JobSpec, WorkOriginShiftsEveryMove) {
  auto lib = library();
  const Heightfield relief = test::random_relief(30, 40, 0.25, 2, 2.0);  // 9.75 x 7.25 mm
  auto base = parse_job_spec(R"({"stock": {"width_mm": 20, "height_mm": 10, "thickness_mm": 8},
      "operations": [{"strategy": "raster-x", "tool": "ball3"}]})",
                             lib);
  auto moved = parse_job_spec(R"({"stock": {"width_mm": 20, "height_mm": 10, "thickness_mm": 8},
      "origin": {"xy": "center", "z": "table"},
      "operations": [{"strategy": "raster-x", "tool": "ball3"}]})",
                              lib);
  ASSERT_TRUE(base && moved);
  auto a = plan_job(relief, *base), b = plan_job(relief, *moved);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->operations[0].moves.size(), b->operations[0].moves.size());
  for (std::size_t i = 0; i < a->operations[0].moves.size(); ++i) {
    const auto &p = a->operations[0].moves[i].end, &q = b->operations[0].moves[i].end;
    EXPECT_NEAR(q.x, p.x - 10, 1e-9);
    EXPECT_NEAR(q.y, p.y - 5, 1e-9);
    EXPECT_NEAR(q.z, p.z + 8, 1e-9);
  }
  EXPECT_NEAR(b->safe_z_mm, a->safe_z_mm + 8, 1e-9);
}

TEST(JobSpec, TheDocumentedExampleParses) {
  // docs/job-spec.md carries a full example between ```json fences; it must stay valid.
  std::ifstream in(std::string(BASSO_SOURCE_DIR) + "/docs/job-spec.md");
  ASSERT_TRUE(in) << "docs/job-spec.md missing";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const auto start = doc.find("```json\n");
  ASSERT_NE(start, std::string::npos);
  const auto end = doc.find("```", start + 8);
  auto job = parse_job_spec(doc.substr(start + 8, end - start - 8), library(), "docs/job-spec.md");
  EXPECT_TRUE(job) << job.error().to_string();
}

}  // namespace
}  // namespace basso::cam
