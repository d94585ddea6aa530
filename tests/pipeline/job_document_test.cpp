// The job document: read once, every problem at once with its field path, the same words as the
// cam job spec and the daemon's checks; tools resolved from the library.
#include "basso/pipeline/job_document.h"

#include <gtest/gtest.h>

#include <string>

namespace basso::pipeline {
namespace {

const cam::ToolLibrary& library() {
  static const cam::ToolLibrary lib = [] {
    auto l = cam::load_tool_library(std::string(BASSO_SOURCE_DIR) + "/config/tools.json");
    EXPECT_TRUE(l) << l.error().to_string();
    return l ? *l : cam::ToolLibrary{};
  }();
  return lib;
}

constexpr const char* kOps =
    R"("operations": [{"name": "finish", "strategy": "raster-x", "tool": "ball3.175"}])";

Result<JobDocument> parse(const std::string& body, DocumentOptions o = {}) {
  o.tools = &library();
  if (o.source.empty()) o.source = "job.json";
  return parse_job_document("{" + body + "}", o);
}

TEST(JobDocument, ReadsTheDaemonKeysTheReliefAndTheToolpathFromOneText) {
  auto doc =
      parse(R"("machine": "router1", "name": "lion", "dry_run": true, "input_kind": "heightmap",
                      "bas_relief": {"width_mm": 80, "pitch_mm": 0.2, "gamma": 2, "invert": true, "mode": "linear"},
                      "stock": {"width_mm": 90, "height_mm": 90, "thickness_mm": 12}, )" +
            std::string(kOps));
  ASSERT_TRUE(doc) << doc.error().to_string();
  EXPECT_EQ(doc->machine, "router1");
  EXPECT_EQ(doc->name, "lion");
  EXPECT_EQ(doc->dry_run, true);
  EXPECT_EQ(doc->input_kind, InputKind::heightmap);
  EXPECT_EQ(doc->present_daemon_keys,
            (std::vector<std::string>{"machine", "name", "dry_run", "input_kind", "bas_relief"}));
  EXPECT_EQ(doc->relief.grid.width_mm, 80);
  EXPECT_EQ(doc->relief.grid.pitch_mm, 0.2);
  EXPECT_EQ(doc->relief.options.gamma, 2);
  EXPECT_TRUE(doc->relief.options.invert);
  EXPECT_EQ(doc->relief.options.mode, ReliefMode::linear);
  ASSERT_TRUE(doc->toolpath);
  EXPECT_EQ(doc->toolpath->stock_width_mm, 90);
  ASSERT_EQ(doc->toolpath->operations.size(), 1u);
  // The tool is resolved: the library's bit, not a name to look up later.
  EXPECT_EQ(doc->toolpath->operations[0].tool, *library().find("ball3.175"));
}

TEST(JobDocument, APlainSpecIsTheCamJobSpec) {
  const std::string text =
      R"({"stock": {"width_mm": 50, "height_mm": 40}, "dialect": "linuxcnc", )" +
      std::string(kOps) + "}";
  auto doc = parse_job_document(text, {.tools = &library(), .source = "job.json"});
  auto cam_job = cam::parse_job_spec(text, library(), "job.json");
  ASSERT_TRUE(doc) << doc.error().to_string();
  ASSERT_TRUE(cam_job);
  EXPECT_TRUE(doc->present_daemon_keys.empty());
  EXPECT_EQ(doc->toolpath->dialect, cam_job->dialect);
  EXPECT_EQ(doc->toolpath->stock_height_mm, cam_job->stock_height_mm);
  EXPECT_EQ(doc->toolpath->operations[0].tool, cam_job->operations[0].tool);
  EXPECT_EQ(doc->relief.grid.width_mm, 100.0) << "no bas_relief: the defaults";
}

// Regression (the merge of the daemon's own readers into the document): every relief option the
// daemon took before reaches BasReliefOptions / MeshReliefOptions.
TEST(JobDocument, EveryReliefAndMeshReliefOptionReachesItsOptions) {
  auto doc = parse(R"("input_kind": "mesh", "bas_relief": {"scaling": "min_max", "tail_percent": 12,
        "presmooth_sigma_px": 1.5, "edge_presmooth": false, "base_gain": 0.5, "base_sigma_px": 16,
        "noise_floor_factor": 2, "tool_radius_mm": 1.5, "tool_aware": false,
        "boost_weak_gradients": true},
      "mesh_relief": {"kind": "high", "method": "gradient", "view": "-y", "depth_mm": 4, "lambda": 0.5,
        "weld_tolerance": 0.001}, )" +
                   std::string(kOps));
  ASSERT_TRUE(doc) << doc.error().to_string();
  const BasReliefOptions& o = doc->relief.options;
  EXPECT_EQ(o.scaling, DepthScaling::min_max);
  EXPECT_EQ(o.tail_percent, 12);
  EXPECT_EQ(o.presmooth_sigma_px, 1.5);
  EXPECT_FALSE(o.edge_presmooth);
  EXPECT_EQ(o.base_gain, 0.5);
  EXPECT_EQ(o.base_sigma_px, 16);
  EXPECT_EQ(o.noise_floor_factor, 2);
  EXPECT_EQ(o.tool_radius_mm, 1.5);
  EXPECT_TRUE(o.boost_weak_gradients);
  EXPECT_FALSE(doc->relief.tool_aware);
  const MeshReliefOptions& m = doc->mesh_relief;
  EXPECT_EQ(m.kind, MeshReliefKind::high);
  EXPECT_EQ(m.method, MeshReliefMethod::gradient);
  EXPECT_EQ(m.view[1], -1);
  EXPECT_EQ(m.depth_mm, 4);
  EXPECT_EQ(m.lambda, 0.5);
  EXPECT_EQ(m.clean.weld_tolerance, 0.001);
  auto bad = parse(R"("mesh_relief": {"kind": "deep", "view": 3}, )" + std::string(kOps));
  ASSERT_FALSE(bad);
  for (const char* line : {"\n  mesh_relief.kind must be bas, high, sunken-lines or sunken",
                           "\n  mesh_relief.view must be a string"})
    EXPECT_NE(bad.error().message.find(line), std::string::npos)
        << line << " in " << bad.error().message;
}

TEST(JobDocument, OneProblemIsThatErrorWithItsField) {
  auto doc = parse(R"("bas_relief": {"gamma": "high"}, )" + std::string(kOps));
  ASSERT_FALSE(doc);
  EXPECT_EQ(doc.error().code, ErrorCode::invalid_spec);
  EXPECT_EQ(doc.error().field, "bas_relief.gamma");
  EXPECT_EQ(doc.error().to_string(), "job.json: bas_relief.gamma: must be a number");
  doc = parse(R"("dry_run": "yes", )" + std::string(kOps));
  ASSERT_FALSE(doc);
  EXPECT_EQ(doc.error().field, "dry_run");
  EXPECT_EQ(doc.error().message.rfind("must be true or false", 0), 0u) << doc.error().message;
  // A range the relief's own validation refuses names the option too.
  doc = parse(R"("bas_relief": {"depth_mm": -1}, )" + std::string(kOps));
  ASSERT_FALSE(doc);
  EXPECT_EQ(doc.error().field, "bas_relief.depth_mm");
}

TEST(JobDocument, CamProblemsAloneKeepCamsWords) {
  const std::string text =
      R"({"stok": {}, "operations": [{"strategy": "raster-x", "tool": "ball3", "stepover_mm": 0}]})";
  auto doc = parse_job_document(text, {.tools = &library(), .source = "job.json"});
  auto cam_job = cam::parse_job_spec(text, library(), "job.json");
  ASSERT_FALSE(doc);
  ASSERT_FALSE(cam_job);
  EXPECT_EQ(doc.error(), cam_job.error());
}

TEST(JobDocument, EveryProblemAtOnceWithItsFieldPath) {
  auto doc =
      parse(R"("machine": 7, "input_kind": "photo", "bas_relief": {"gamma": "high", "colour": 1},
                      "stok": {}, "operations": [{"strategy": "raster-x", "tool": "ball3", "stepover_mm": 0}])");
  ASSERT_FALSE(doc);
  const Error& e = doc.error();
  EXPECT_EQ(e.code, ErrorCode::invalid_spec);
  EXPECT_EQ(e.file, "job.json");
  for (const char* line :
       {"\n  machine must be a string", "\n  input_kind must be image, heightmap, gcode or mesh",
        "\n  bas_relief.gamma must be a number", "\n  bas_relief.colour unknown relief option",
        "\n  stok is not a known field", "\n  operations[0].stepover_mm must be > 0"})
    EXPECT_NE(e.message.find(line), std::string::npos) << line << " in " << e.message;
  EXPECT_EQ(e.message.rfind("job document: 6 problems", 0), 0u) << e.message;
}

TEST(JobDocument, GcodeJobsHaveNoToolpathPartAndNeedNoTools) {
  auto doc =
      parse_job_document(R"({"machine": "router1", "dry_run": false})", {.kind = InputKind::gcode});
  ASSERT_TRUE(doc) << doc.error().to_string();
  EXPECT_FALSE(doc->toolpath);
  EXPECT_EQ(doc->machine, "router1");
  // The document's own input_kind decides when the caller does not.
  doc = parse(R"("input_kind": "gcode")");
  ASSERT_TRUE(doc) << doc.error().to_string();
  EXPECT_FALSE(doc->toolpath);
}

TEST(JobDocument, RejectsTextThatIsNotAJsonObject) {
  auto doc =
      parse_job_document("{\"operations\": [", {.tools = &library(), .source = "broken.json"});
  ASSERT_FALSE(doc);
  EXPECT_EQ(doc.error().code, ErrorCode::parse_error);
  EXPECT_EQ(doc.error().to_string(), "broken.json: job spec is not valid JSON");
  doc = parse_job_document("[1, 2]", {.tools = &library(), .source = "list.json"});
  ASSERT_FALSE(doc);
  EXPECT_EQ(doc.error().code, ErrorCode::invalid_spec);
  EXPECT_NE(doc.error().message.find("must be a JSON object"), std::string::npos);
}

TEST(InputKind, NamesRoundTrip) {
  for (auto k : {InputKind::image, InputKind::heightmap, InputKind::gcode})
    EXPECT_EQ(input_kind_from(to_string(k)), k);
  EXPECT_FALSE(input_kind_from("photo"));
}

}  // namespace
}  // namespace basso::pipeline
