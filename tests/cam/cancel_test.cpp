// Cancellation of the toolpath computations (CancelToken, basso/base/cancel.h): a pre-cancelled
// token makes every long function return ErrorCode::cancelled, a token cancelled part way (from
// the progress callback, so the point is deterministic) stops the work before the end, and an
// untouched token changes nothing.
#include <gtest/gtest.h>

#include "basso/cam/cl/cl_map.h"
#include "basso/cam/job_spec.h"
#include "basso/cam/strategy/raster.h"
#include "basso/cam/strategy/roughing.h"
#include "toolpath_checks.h"

namespace basso::cam {
namespace {

Tool ball(double d) { return test::make_tool(ToolKind::ball, d); }
Tool flat(double d) { return test::make_tool(ToolKind::flat, d); }

CancelToken cancelled_token() {
  CancelToken t;
  t.cancel();
  return t;
}

TEST(CamCancel, CopiesShareOneFlag) {
  CancelToken a;
  const CancelToken b = a;
  EXPECT_FALSE(b.cancelled());
  a.cancel();
  EXPECT_TRUE(b.cancelled());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, CancelToken{});
}

TEST(CamCancel, ClMapAndRowReturnCancelled) {
  const Heightfield f = test::random_relief(40, 50, 0.2, 3);
  ClMapOptions o;
  o.cancel = cancelled_token();
  auto map = cutter_location_map(f, ball(2.0), o);
  ASSERT_FALSE(map);
  EXPECT_EQ(map.error().code, ErrorCode::cancelled);
  auto row = cutter_location_row(f, ball(2.0), 10, o);
  ASSERT_FALSE(row);
  EXPECT_EQ(row.error().code, ErrorCode::cancelled);
  // The same calls with a live token succeed.
  EXPECT_TRUE(cutter_location_map(f, ball(2.0), ClMapOptions{}));
  EXPECT_TRUE(cutter_location_row(f, ball(2.0), 10, ClMapOptions{}));
}

TEST(CamCancel, RasterFinishReturnsCancelled) {
  const Heightfield f = test::random_relief(60, 60, 0.2, 5);
  RasterOptions o;
  o.axis = RasterAxis::xy;
  o.stepover_mm = 0.2;
  o.cancel = cancelled_token();
  auto op = raster_finish(f, ball(2.0), o);
  ASSERT_FALSE(op);
  EXPECT_EQ(op.error().code, ErrorCode::cancelled);
}

TEST(CamCancel, RasterStopsPartWayWhenCancelledDuringTheRun) {
  const Heightfield f = test::random_relief(120, 80, 0.2, 6);
  RasterOptions o;
  o.axis = RasterAxis::xy;
  o.stepover_mm = 0.2;  // 120 X passes, then 80 Y passes
  double furthest = 0.0;
  int reports = 0;
  o.progress = [&](double fraction) {
    furthest = std::max(furthest, fraction);
    if (++reports == 1) o.cancel.cancel();  // after the first 8 passes of the X group
  };
  auto op = raster_finish(f, ball(2.0), o);
  ASSERT_FALSE(op);
  EXPECT_EQ(op.error().code, ErrorCode::cancelled);
  EXPECT_LT(furthest, 0.5);  // the Y group (the second half of the progress) never started
}

TEST(CamCancel, RoughingReturnsCancelledBeforeAndBetweenLevels) {
  const Heightfield f = test::random_relief(50, 60, 0.2, 7, 4.0);
  RoughingOptions o;
  o.stepdown_mm = 0.5;
  o.cancel = cancelled_token();
  auto op = rough_z_level(f, flat(3.0), o);
  ASSERT_FALSE(op);
  EXPECT_EQ(op.error().code, ErrorCode::cancelled);

  RoughingOptions part;
  part.stepdown_mm = 0.5;  // several levels over a 4 mm deep relief
  int levels_done = 0;
  part.progress = [&](double) {
    ++levels_done;
    part.cancel.cancel();
  };
  auto stopped = rough_z_level(f, flat(3.0), part);
  ASSERT_FALSE(stopped);
  EXPECT_EQ(stopped.error().code, ErrorCode::cancelled);
  EXPECT_EQ(levels_done, 1);  // stopped right after the first level
}

JobSpec two_operation_job() {
  JobSpec job;
  OperationSpec rough;
  rough.name = "rough";
  rough.strategy = Strategy::rough;
  rough.tool = flat(3.0);
  rough.stepdown_mm = 1.0;
  OperationSpec finish;
  finish.name = "finish";
  finish.strategy = Strategy::raster_x;
  finish.tool = ball(2.0);
  finish.stepover_mm = 0.4;
  job.operations = {rough, finish};
  return job;
}

TEST(CamCancel, PlanJobReturnsCancelledBeforeAndBetweenOperations) {
  const Heightfield f = test::random_relief(50, 50, 0.2, 8, 3.0);
  JobSpec job = two_operation_job();
  ASSERT_TRUE(plan_job(f, job));  // the job itself is fine
  job.cancel = cancelled_token();
  auto pre = plan_job(f, job);
  ASSERT_FALSE(pre);
  EXPECT_EQ(pre.error().code, ErrorCode::cancelled);

  JobSpec part = two_operation_job();
  std::size_t last_operation = 0;
  auto planned = plan_job(f, part, [&](double fraction, std::size_t operation) {
    last_operation = std::max(last_operation, operation);
    if (fraction >= 0.5) part.cancel.cancel();  // the first operation is complete
  });
  ASSERT_FALSE(planned);
  EXPECT_EQ(planned.error().code, ErrorCode::cancelled);
  EXPECT_EQ(last_operation, 0u);  // the raster finish never ran
}

}  // namespace
}  // namespace basso::cam
