#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "basso/cam/simulate/machine_profile.h"
#include "basso/cam/simulate/run_time_planner.h"

namespace basso::cam {
namespace {

const std::filesystem::path kMachines =
    std::filesystem::path(BASSO_SOURCE_DIR) / "config" / "machines";

TEST(MachineProfile, ShippedProfilesLoadAndValidate) {
  auto grbl = load_machine_profile(kMachines / "grbl-defaults.json");
  ASSERT_TRUE(grbl) << grbl.error().to_string();
  EXPECT_EQ(grbl->name, "grbl-defaults");
  EXPECT_EQ(*grbl, MachineProfile{});  // the struct's defaults are GRBL's
  auto hobby = load_machine_profile(kMachines / "hobby-router.json");
  ASSERT_TRUE(hobby) << hobby.error().to_string();
  EXPECT_EQ(hobby->name, "hobby-router");
  EXPECT_DOUBLE_EQ(hobby->max_rate_mm_per_min[0], 5000.0);
  EXPECT_EQ(hobby->planner_blocks, 15);
  for (const auto& entry : std::filesystem::directory_iterator(kMachines))
    EXPECT_TRUE(load_machine_profile(entry.path())) << entry.path();
}

TEST(MachineProfile, JsonRoundTrip) {
  MachineProfile m;
  m.name = "custom";
  m.accel_mm_per_s2 = {123, 234, 56};
  m.junction_deviation_mm = 0.02;
  m.planner_blocks = 31;
  auto back = parse_machine_profile(to_json(m));
  ASSERT_TRUE(back) << back.error().to_string();
  EXPECT_EQ(*back, m);
}

TEST(MachineProfile, ListsEveryProblemAtOnce) {
  auto r =
      parse_machine_profile(R"({"name": "bad", "accel_mm_per_s2": [10, -1, 0], "planner_blocks": 0,
                                     "junction_deviation_mm": "x", "speed": 3})",
                            "bad.json");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::invalid_spec);
  EXPECT_EQ(r.error().file, "bad.json");
  const std::string& m = r.error().message;
  for (const char* part : {"accel_mm_per_s2[1]", "accel_mm_per_s2[2]", "planner_blocks",
                           "junction_deviation_mm", "speed is not a machine profile field"})
    EXPECT_NE(m.find(part), std::string::npos) << part << " in " << m;
  EXPECT_EQ(m.find("accel_mm_per_s2[0]"), std::string::npos);
}

TEST(MachineProfile, BadFilesAndShapes) {
  EXPECT_EQ(load_machine_profile("/nonexistent/machine.json").error().code,
            ErrorCode::file_not_found);
  EXPECT_EQ(parse_machine_profile("{ not json").error().code, ErrorCode::parse_error);
  EXPECT_EQ(parse_machine_profile("[1, 2]").error().code, ErrorCode::invalid_spec);
  auto wrong = parse_machine_profile(R"({"travel_mm": [1, 2]})");
  ASSERT_FALSE(wrong);
  EXPECT_EQ(wrong.error().field, "travel_mm");
  MachineProfile m;
  m.max_rate_mm_per_min[2] = std::nan("");
  EXPECT_EQ(validate(m).error().field, "max_rate_mm_per_min[2]");
  // The planner refuses an invalid profile through estimate_run_time.
  EXPECT_FALSE(estimate_run_time(Toolpath{}, m));
}

}  // namespace
}  // namespace basso::cam
