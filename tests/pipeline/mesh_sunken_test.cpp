// The sunken kinds of the "mesh_relief" section (issue 15): every key reaches MeshSunkenSpec with
// the CLI's defaults, a key of the other kinds or a value out of range is a problem with its field,
// and the mesh stage makes them from a real model file: background exactly 0, everything <= 0.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "basso/pipeline/job_document.h"
#include "basso/pipeline/stages.h"
#include "support/mesh_fixtures.h"

namespace basso::pipeline {
namespace {

constexpr const char* kOps =
    R"("operations": [{"name": "finish", "strategy": "raster-x", "tool": "ball3.175"}])";

Result<JobDocument> parse(const std::string& mesh_relief) {
  static const auto lib =
      cam::load_tool_library(std::string(BASSO_SOURCE_DIR) + "/config/tools.json");
  EXPECT_TRUE(lib);
  return parse_job_document(
      R"({"input_kind": "mesh", "mesh_relief": )" + mesh_relief + ", " + kOps + "}",
      {.tools = &*lib, .source = "job.json"});
}

void expect_problem(const std::string& mesh_relief, const std::string& field,
                    const std::string& fragment) {
  auto doc = parse(mesh_relief);
  ASSERT_FALSE(doc) << mesh_relief;
  const std::string text = doc.error().to_string();
  EXPECT_NE(text.find(field), std::string::npos) << text;
  EXPECT_NE(text.find(fragment), std::string::npos) << text;
}

TEST(MeshSunkenSpec, TheKindsTakeTheCliDefaults) {
  for (const auto& [name, kind] : {std::pair{"sunken-lines", MeshSunkenKind::lines},
                                   std::pair{"sunken", MeshSunkenKind::smooth}}) {
    auto doc = parse(std::string(R"({"kind": ")") + name + R"("})");
    ASSERT_TRUE(doc) << doc.error().to_string();
    ASSERT_TRUE(doc->mesh_sunken);
    const MeshSunkenSpec& s = *doc->mesh_sunken;
    EXPECT_EQ(s.kind, kind);
    EXPECT_EQ(to_string(s.kind), name);
    EXPECT_EQ(s.depth_mm, 2.0);  // `basso relief MODEL --kind ...` without --depth-mm
    const MeshLineOptions cli;   // the CLI starts from core's defaults too
    EXPECT_EQ(s.lines.width_mm, cli.width_mm);
    EXPECT_EQ(s.lines.pitch_mm, cli.pitch_mm);
    EXPECT_EQ(s.lines.crease_angle_deg, cli.crease_angle_deg);
    EXPECT_EQ(s.lines.suggestive_threshold, cli.suggestive_threshold);
    EXPECT_EQ(s.lines.stroke_width_px, cli.stroke_width_px);
    EXPECT_EQ(s.lines.view, cli.view);
    EXPECT_FALSE(s.lines.up);
  }
  auto bas = parse(R"({"kind": "high"})");
  ASSERT_TRUE(bas) << bas.error().to_string();
  EXPECT_FALSE(bas->mesh_sunken) << "bas and high stay MeshReliefOptions";
}

TEST(MeshSunkenSpec, EveryKeyReachesItsOption) {
  auto doc = parse(R"({"kind": "sunken", "view": "-y", "up": "+x", "height_mm": 30,
      "pitch_mm": 0.2, "depth_mm": 1.5, "crease_deg": 45, "suggestive_threshold": 3,
      "smoothing_passes": 2, "stroke_width_px": 4, "contours": false, "creases": true,
      "suggestive": false, "weld_tolerance": 0.001})");
  ASSERT_TRUE(doc) << doc.error().to_string();
  const MeshSunkenSpec& s = *doc->mesh_sunken;
  EXPECT_EQ(s.depth_mm, 1.5);
  EXPECT_EQ(s.lines.view, (Vec3d{0, -1, 0}));
  EXPECT_EQ(*s.lines.up, (Vec3d{1, 0, 0}));
  EXPECT_EQ(s.lines.width_mm, 0);
  EXPECT_EQ(s.lines.height_mm, 30);
  EXPECT_EQ(s.lines.pitch_mm, 0.2);
  EXPECT_EQ(s.lines.crease_angle_deg, 45);
  EXPECT_EQ(s.lines.suggestive_threshold, 3);
  EXPECT_EQ(s.lines.smoothing_passes, 2);
  EXPECT_EQ(s.lines.stroke_width_px, 4);
  EXPECT_FALSE(s.lines.contours);
  EXPECT_TRUE(s.lines.creases);
  EXPECT_FALSE(s.lines.suggestive);
  EXPECT_EQ(doc->mesh_relief.clean.weld_tolerance, 0.001) << "welding is shared by every kind";
}

TEST(MeshSunkenSpec, BadValuesAreProblemsWithTheirField) {
  expect_problem(R"({"kind": "engraved"})", "mesh_relief.kind",
                 "must be bas, high, sunken-lines or sunken");
  expect_problem(R"({"kind": "sunken", "lambda": 0.5})", "mesh_relief.lambda",
                 "applies to kind bas or high only, not sunken");
  expect_problem(R"({"kind": "sunken-lines", "method": "gradient"})", "mesh_relief.method",
                 "bas or high only");
  expect_problem(R"({"crease_deg": 30})", "mesh_relief.crease_deg",
                 "applies to kind sunken-lines or sunken only");
  expect_problem(R"({"kind": "sunken-lines", "crease_deg": 200})", "mesh_relief.crease_deg",
                 "must be in (0, 180) degrees");
  expect_problem(R"({"kind": "sunken-lines", "crease_deg": "sharp"})", "mesh_relief.crease_deg",
                 "must be a number");
  expect_problem(R"({"kind": "sunken", "smoothing_passes": 1.5})", "mesh_relief.smoothing_passes",
                 "whole number");
  expect_problem(R"({"kind": "sunken", "smoothing_passes": 5000})", "mesh_relief.smoothing_passes",
                 "[0, 1000]");
  expect_problem(R"({"kind": "sunken", "contours": "no"})", "mesh_relief.contours",
                 "true or false");
  expect_problem(R"({"kind": "sunken", "stroke_width_px": 0.5})", "mesh_relief.stroke_width_px",
                 "[1, 50]");
  expect_problem(R"({"kind": "sunken", "depth_mm": 0})", "mesh_relief.depth_mm", "(0, 1000]");
  expect_problem(R"({"kind": "sunken-lines", "contours": false, "creases": false,
      "suggestive": false})",
                 "mesh_relief.contours", "nothing to draw");
  expect_problem(R"({"kind": "sunken", "view": "sideways"})", "mesh_relief.view",
                 "not a direction");
  expect_problem(R"({"kind": "sunken", "width_mm": 20, "height_mm": 20})", "mesh_relief.height_mm",
                 "exactly one of width_mm and height_mm");
}

class MeshSunkenStage : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& bytes) {
    dir_ =
        std::filesystem::temp_directory_path() /
        ("basso-mesh-sunken-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    const auto path = dir_ / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path.string();
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  static MeshReliefInput input(const std::string& path, const std::string& section) {
    auto doc = parse(section);
    EXPECT_TRUE(doc) << doc.error().to_string();
    return {.model = path, .options = doc->mesh_relief, .sunken = doc->mesh_sunken};
  }
  std::filesystem::path dir_;
};

TEST_F(MeshSunkenStage, EngravedLinesOfATorus) {
  const std::string path = write("torus.stl", test::stl_binary(test::torus(2.0, 0.6, 48, 24)));
  auto stage = mesh_relief_stage(
      input(path, R"({"kind": "sunken-lines", "width_mm": 30, "pitch_mm": 0.2, "depth_mm": 1.2})"));
  ASSERT_TRUE(stage) << stage.error().to_string();
  ASSERT_TRUE(stage->sunken);
  EXPECT_EQ(stage->sunken->kind, MeshSunkenKind::lines);
  EXPECT_GT(stage->sunken->shown[static_cast<int>(MeshLineKind::contour)], 0u);
  const Heightfield& f = stage->relief.field;
  const HeightRange range = height_range(f);
  EXPECT_EQ(range.max, 0.0f) << "the background is the uncut stock top";
  EXPECT_NEAR(range.min, -1.2, 0.012);
  EXPECT_EQ(f.heights.front(), 0.0f) << "a corner is background";
  EXPECT_EQ(stage->relief.depth_mm, 1.2);
  // Seen from above, the visible half of the tube goes from its top down to its equators: r deep.
  EXPECT_NEAR(stage->relief.model_depth_mm, 0.6 * stage->relief.mm_per_unit, 0.05);
  EXPECT_GT(stage->relief.foreground, 0u);
}

TEST_F(MeshSunkenStage, SmoothSunkenReliefOfASphereStaysInTheBox) {
  const std::string path = write("ball.obj", test::obj_text(test::icosphere(3, 1.0)));
  auto stage = mesh_relief_stage(
      input(path, R"({"kind": "sunken", "width_mm": 20, "pitch_mm": 0.25, "depth_mm": 2})"));
  ASSERT_TRUE(stage) << stage.error().to_string();
  const Heightfield& f = stage->relief.field;
  for (std::size_t i = 0; i < f.size(); ++i) {
    ASSERT_LE(f.heights[i], 0.0f) << i;
    ASSERT_GE(f.heights[i], -2.0f - 1e-5f) << i;
    if (!f.mask[i]) {
      ASSERT_EQ(f.heights[i], 0.0f) << "outside the figure: " << i;
    }
  }
  const auto& e = stage->sunken->energies;
  ASSERT_FALSE(e.empty());
  for (std::size_t k = 1; k < e.size(); ++k) EXPECT_LE(e[k].total, e[k - 1].total) << k;
}

TEST_F(MeshSunkenStage, NoFigureOrNoLineIsAClearError) {
  const std::string plate = write("plate.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  auto edge_on = mesh_relief_stage(input(plate, R"({"kind": "sunken", "view": "+x"})"));
  ASSERT_FALSE(edge_on);
  EXPECT_EQ(edge_on.error().code, ErrorCode::bad_format);
  EXPECT_NE(edge_on.error().message.find("the view sees nothing"), std::string::npos)
      << edge_on.error().to_string();
  // From above, a flat plate without its outline has no crease and no suggestive contour.
  auto blank = mesh_relief_stage(
      input(plate, R"({"kind": "sunken-lines", "contours": false, "width_mm": 10})"));
  ASSERT_FALSE(blank);
  EXPECT_NE(blank.error().message.find("the line drawing is empty"), std::string::npos)
      << blank.error().to_string();
}

}  // namespace
}  // namespace basso::pipeline
