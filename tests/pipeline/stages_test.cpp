// The stages on a real picture: the same relief as core's recipe, the toolpath and G-code of
// cam, the dry run's stock placed where plan_job cut, cancellation and progress.
#include "basso/pipeline/stages.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "basso/cam/gcode/gcode_writer.h"
#include "basso/cam/placement.h"
#include "basso/core/image_io.h"
#include "basso/core/relief_from_picture.h"

namespace basso::pipeline {
namespace {

const std::string kEmblem = std::string(BASSO_SOURCE_DIR) + "/examples/emblem.png";

JobDocument emblem_document(const std::string& extra = "") {
  static const auto lib =
      cam::load_tool_library(std::string(BASSO_SOURCE_DIR) + "/config/tools.json");
  EXPECT_TRUE(lib);
  std::ifstream in(std::string(BASSO_SOURCE_DIR) + "/examples/emblem-job.json");
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  if (!extra.empty()) text.insert(text.find('{') + 1, extra + ",");
  auto doc = parse_job_document(text, {.tools = &*lib, .source = "emblem-job.json"});
  EXPECT_TRUE(doc) << doc.error().to_string();
  return *doc;
}

ReliefInput emblem_input(const JobDocument& doc) {
  return {.picture = kEmblem, .kind = InputKind::image, .spec = doc.relief, .max_megapixels = 64};
}

TEST(ReliefStage, IsCoresRecipeOnTheLoadedPicture) {
  const JobDocument doc = emblem_document();
  auto stage = relief_stage(emblem_input(doc));
  ASSERT_TRUE(stage) << stage.error().to_string();
  EXPECT_EQ(stage->picture_rows, 400);
  EXPECT_EQ(stage->picture_cols, 400);
  EXPECT_NEAR(stage->relief.width_mm(), 60.0, 1e-9);
  EXPECT_GE(stage->decode_s, 0.0);
  EXPECT_GT(stage->relief_s, 0.0);
  auto picture = load_gray_image(kEmblem);
  ASSERT_TRUE(picture);
  auto direct = relief_from_picture(*picture, doc.relief.grid, doc.relief.options);
  ASSERT_TRUE(direct);
  EXPECT_EQ(stage->relief, *direct);
  const HeightRange range = height_range(stage->relief);
  EXPECT_NEAR(range.min, -3.0, 1e-4);
  EXPECT_LE(range.max, 0.0f);
}

TEST(ToolpathStage, IsPlanJobAndTheWriterAndReportsProgress) {
  const JobDocument doc = emblem_document();
  auto relief = relief_stage(emblem_input(doc));
  ASSERT_TRUE(relief);
  std::vector<double> fractions;
  StageControl control;
  control.progress = [&](double f, std::string_view what) {
    fractions.push_back(f);
    EXPECT_EQ(what, "finish");
  };
  auto planned = toolpath_stage(relief->relief, *doc.toolpath, control);
  ASSERT_TRUE(planned) << planned.error().to_string();
  ASSERT_FALSE(fractions.empty());
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
  auto direct = cam::plan_job(relief->relief, *doc.toolpath);
  ASSERT_TRUE(direct);
  EXPECT_EQ(planned->toolpath.move_count(), direct->move_count());
  EXPECT_EQ(planned->gcode, *cam::write_gcode(*direct, cam::gcode_options(*doc.toolpath)));
}

TEST(DryRunStage, CarvesTheStockWherePlanJobPlacedTheRelief) {
  // "z": "table" is the regression: the dry run started the tool at work Z 0, the table, so its
  // first move cut through the stock and the report showed a gouge of about its thickness.
  for (const char* origin : {R"("origin": {"xy": "lower_left"})", R"("origin": {"xy": "center"})",
                             R"("origin": {"xy": "center", "z": "table"})"}) {
    const JobDocument doc = emblem_document(origin);
    auto relief = relief_stage(emblem_input(doc));
    ASSERT_TRUE(relief);
    auto planned = toolpath_stage(relief->relief, *doc.toolpath);
    ASSERT_TRUE(planned);
    auto dry = dry_run_stage(relief->relief, *doc.toolpath, planned->toolpath);
    ASSERT_TRUE(dry) << dry.error().to_string();
    const cam::Placement placed = cam::place(*doc.toolpath, relief->relief);
    EXPECT_DOUBLE_EQ(dry->target.origin_x_mm, 5.0 + placed.work_dx_mm) << origin;
    EXPECT_DOUBLE_EQ(dry->options.stock.origin_x_mm, placed.work_dx_mm);
    EXPECT_DOUBLE_EQ(dry->options.stock.top_z_mm, placed.work_dz_mm);
    EXPECT_DOUBLE_EQ(dry->options.start.z, placed.work_dz_mm);
    EXPECT_DOUBLE_EQ(dry->options.stock.size_x_mm, 70.0);
    // Placed right, the finishing pass carves the relief without gouging it.
    ASSERT_TRUE(dry->report.target);
    EXPECT_LE(dry->report.target->max_gouge_mm, dry->options.tolerance_mm) << origin;
    EXPECT_EQ(dry->report.rapid_into_material_count, 0u) << origin;
  }
}

TEST(Stages, ReturnCancelledOnceTheTokenIs) {
  const JobDocument doc = emblem_document();
  StageControl control;
  control.cancel.cancel();
  auto relief = relief_stage(emblem_input(doc), control);
  ASSERT_FALSE(relief);
  EXPECT_EQ(relief.error().code, ErrorCode::cancelled);
  auto fresh = relief_stage(emblem_input(doc));
  ASSERT_TRUE(fresh);
  auto planned = toolpath_stage(fresh->relief, *doc.toolpath, control);
  ASSERT_FALSE(planned);
  EXPECT_EQ(planned.error().code, ErrorCode::cancelled);
  auto ok = toolpath_stage(fresh->relief, *doc.toolpath);
  ASSERT_TRUE(ok);
  auto dry = dry_run_stage(fresh->relief, *doc.toolpath, ok->toolpath, control);
  ASSERT_FALSE(dry);
  EXPECT_EQ(dry.error().code, ErrorCode::cancelled);
}

TEST(ProgramStage, ReadsTheProgramBackAndTimesIt) {
  const JobDocument doc = emblem_document();
  auto relief = relief_stage(emblem_input(doc));
  ASSERT_TRUE(relief);
  auto planned = toolpath_stage(relief->relief, *doc.toolpath);
  ASSERT_TRUE(planned);
  auto checked =
      program_stage(planned->gcode, cam::GcodeDialect::grbl, cam::MachineProfile{}, "program.nc");
  ASSERT_TRUE(checked) << checked.error().to_string();
  EXPECT_GT(checked->estimate.planned_s, 0.0);
  EXPECT_GT(checked->toolpath.move_count(), 100u);
  auto bad = program_stage("G1 X\n", cam::GcodeDialect::grbl, cam::MachineProfile{}, "bad.nc");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().file, "bad.nc");
  EXPECT_EQ(bad.error().line, 1);
}

TEST(MmText, ThreeDecimalsAtMostAndNoTrailingZeros) {
  EXPECT_EQ(mm_text(1.0), "1");
  EXPECT_EQ(mm_text(0.25), "0.25");
  EXPECT_EQ(mm_text(0.0126), "0.013");
}

}  // namespace
}  // namespace basso::pipeline
