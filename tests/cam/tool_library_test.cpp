// The tool library: config/tools.json loads and is sane; bad libraries are rejected with every
// problem named by its field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "basso/cam/tool_library.h"

namespace basso::cam {
namespace {

TEST(ToolLibrary, ShippedLibraryHasTheCommonRouterBits) {
  auto lib = load_tool_library(std::string(BASSO_SOURCE_DIR) + "/config/tools.json");
  ASSERT_TRUE(lib) << lib.error().to_string();
  for (const char* name :
       {"flat6", "flat6.35", "ball3.175", "ball6", "taper1-10", "vbit60", "vbit90"})
    EXPECT_NE(lib->find(name), nullptr) << name;
  const Tool* v60 = lib->find("vbit60");
  ASSERT_NE(v60, nullptr);
  EXPECT_EQ(v60->kind, ToolKind::vbit);
  EXPECT_EQ(v60->included_angle_deg, 60.0);
  const Tool* quarter = lib->find("flat6.35");
  EXPECT_DOUBLE_EQ(quarter->diameter_mm, 6.35);  // 1/4"
  const Tool* taper = lib->find("taper1-10");
  EXPECT_EQ(taper->kind, ToolKind::tapered_ball);
  EXPECT_EQ(taper->tip_diameter_mm, 1.0);
  EXPECT_EQ(taper->taper_half_angle_deg, 10.0);
  for (const Tool& t : lib->tools) {
    EXPECT_TRUE(validate(t)) << t.name;
    EXPECT_GT(t.feed_mm_per_min, 0) << t.name;
    EXPECT_GT(t.plunge_mm_per_min, 0) << t.name;
    EXPECT_LE(t.plunge_mm_per_min, t.feed_mm_per_min) << t.name;
    EXPECT_GT(t.spindle_rpm, 0) << t.name;
    EXPECT_GT(t.stepover_mm, 0) << t.name;
    EXPECT_LE(t.stepover_mm, t.diameter_mm) << t.name;
  }
}

TEST(ToolLibrary, ListsEveryProblemWithItsField) {
  const char* json = R"({"tools": [
      {"name": "a", "kind": "ball", "diameter_mm": -3},
      {"name": "b", "kind": "spoon", "diameter_mm": 3},
      {"name": "a", "kind": "vbit", "diameter_mm": 6, "included_angle_deg": 200},
      {"kind": "flat", "diameter_mm": 6, "colour": "red"},
      {"name": "c", "kind": "flat", "diameter_mm": "six"}
  ]})";
  std::vector<Error> problems;
  auto lib = parse_tool_library(json, "tools.json", &problems);
  ASSERT_FALSE(lib);
  EXPECT_EQ(lib.error().code, ErrorCode::invalid_spec);
  EXPECT_EQ(lib.error().file, "tools.json");
  std::vector<std::string> fields;
  for (const auto& p : problems) fields.push_back(p.field);
  auto has = [&](const std::string& f) {
    return std::find(fields.begin(), fields.end(), f) != fields.end();
  };
  EXPECT_TRUE(has("tools[0].diameter_mm"));
  EXPECT_TRUE(has("tools[1].kind"));
  EXPECT_TRUE(has("tools[2].included_angle_deg"));
  EXPECT_TRUE(has("tools[2].name"));  // duplicate "a"
  EXPECT_TRUE(has("tools[3].colour"));
  EXPECT_TRUE(has("tools[3].name"));  // missing
  EXPECT_TRUE(has("tools[4].diameter_mm"));
  // The one error's message carries every problem, one per line.
  EXPECT_NE(lib.error().message.find("tools[0].diameter_mm must be a number > 0"),
            std::string::npos)
      << lib.error().message;
  EXPECT_NE(lib.error().message.find("spoon"), std::string::npos);
}

TEST(ToolLibrary, RejectsNonJsonAndMissingFiles) {
  auto bad = parse_tool_library("{ not json", "x.json");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::parse_error);
  auto no_tools = parse_tool_library(R"({"bits": []})");
  ASSERT_FALSE(no_tools);
  EXPECT_NE(no_tools.error().message.find("tools must be an array"), std::string::npos);
  auto missing = load_tool_library("/nonexistent/tools.json");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::file_not_found);
  EXPECT_EQ(missing.error().file, "/nonexistent/tools.json");
  const auto dir = std::filesystem::temp_directory_path();
  auto unreadable = load_tool_library(dir.string());
  ASSERT_FALSE(unreadable);
  EXPECT_EQ(unreadable.error().code, ErrorCode::file_unreadable);
}

TEST(ToolLibrary, FindsByNameAndListsNames) {
  auto lib = parse_tool_library(R"({"tools": [
      {"name": "x", "kind": "flat", "diameter_mm": 2},
      {"name": "y", "kind": "ball", "diameter_mm": 1}]})");
  ASSERT_TRUE(lib) << lib.error().to_string();
  EXPECT_EQ(lib->find("y")->kind, ToolKind::ball);
  EXPECT_EQ(lib->find("z"), nullptr);
  EXPECT_EQ(lib->names(), "x, y");
}

}  // namespace
}  // namespace basso::cam
