#include <gtest/gtest.h>

#include "basso/base/error.h"
#include "basso/base/grbl_codes.h"
#include "basso/core/heightfield.h"

using namespace basso;

TEST(Error, FormatsFileLineColumnAndField) {
  Error e{ErrorCode::parse_error, "bad number", "job.nc", 12, 4, {}};
  EXPECT_EQ(e.to_string(), "job.nc:12:4: bad number");
  Error f{ErrorCode::invalid_spec, "must be > 0", {}, 0, 0, "operations[1].stepover_mm"};
  EXPECT_EQ(f.to_string(), "operations[1].stepover_mm: must be > 0");
}

TEST(Error, MapsCodesToHttpAndExitStatus) {
  EXPECT_EQ(http_status(ErrorCode::not_found), 404);
  EXPECT_EQ(http_status(ErrorCode::conflict), 409);
  EXPECT_EQ(http_status(ErrorCode::invalid_spec), 422);
  EXPECT_EQ(exit_status(ErrorCode::bad_format), 2);
  EXPECT_EQ(exit_status(ErrorCode::internal), 1);
  EXPECT_EQ(to_string(ErrorCode::too_large), "too_large");
}

TEST(Heightfield, RangeIgnoresMaskedOutSamples) {
  Heightfield h(2, 2, 0.5, -1.0f);
  h.at(0, 0) = -3.0f;
  h.at(1, 1) = 0.0f;
  EXPECT_EQ(height_range(h).min, -3.0f);
  h.mask = {0, 1, 1, 1};
  EXPECT_EQ(height_range(h).min, -1.0f);
  EXPECT_EQ(height_range(h).max, 0.0f);
  EXPECT_DOUBLE_EQ(h.width_mm(), 0.5);
}

TEST(GrblCodes, KnowsErrorAndAlarmTexts) {
  EXPECT_NE(grbl::error_message(22).find("feed rate"), std::string_view::npos);
  EXPECT_NE(grbl::alarm_message(1).find("Hard limit"), std::string_view::npos);
  EXPECT_EQ(grbl::error_message(99), "unknown error");
}
