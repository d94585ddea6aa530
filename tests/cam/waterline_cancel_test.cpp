// Cancellation of the waterline strategy (CancelToken, basso/base/cancel.h): a pre-cancelled token
// returns ErrorCode::cancelled, a token cancelled from the first progress report stops the loop
// repair part way, and an untouched token changes nothing.
#include <gtest/gtest.h>

#include "basso/cam/strategy/waterline.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

TEST(WaterlineCancel, PreCancelledAndPartWay) {
  const Heightfield f = test::random_relief(60, 70, 0.2, 9, 4.0);
  const Tool ball = test::make_tool(ToolKind::ball, 2.0);
  WaterlineOptions o;
  o.stepdown_mm = 0.25;
  ASSERT_TRUE(waterline_finish(f, ball, o));

  WaterlineOptions pre = o;
  pre.cancel.cancel();
  auto none = waterline_finish(f, ball, pre);
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().code, ErrorCode::cancelled);

  WaterlineOptions part = o;
  double furthest = 0.0;
  part.progress = [&](double fraction) {
    furthest = std::max(furthest, fraction);
    part.cancel.cancel();
  };
  auto stopped = waterline_finish(f, ball, part);
  ASSERT_FALSE(stopped);
  EXPECT_EQ(stopped.error().code, ErrorCode::cancelled);
  EXPECT_LT(furthest, 1.0);  // the repair of the remaining loops was skipped
}

}  // namespace
}  // namespace basso::cam
