// Cancellation of the relief computations (CancelToken, basso/base/cancel.h): a pre-cancelled
// token makes make_bas_relief (every mode) and solve_poisson_neumann return ErrorCode::cancelled;
// a token cancelled from another thread during the run gives either the complete relief (equal
// to an uncancelled run) or cancelled — never a partial result.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "basso/core/bas_relief.h"
#include "basso/core/poisson.h"
#include "core/bas_relief_fixtures.h"

namespace basso {
namespace {

CancelToken cancelled_token() {
  CancelToken t;
  t.cancel();
  return t;
}

TEST(CoreCancel, BasReliefReturnsCancelledInEveryMode) {
  const GrayImage image = testing_fixtures::dome_with_bumps(64, 80, true);
  struct Case {
    const char* name;
    ReliefMode mode;
    bool bilateral;
  };
  for (const Case& c :
       {Case{"gradient", ReliefMode::gradient, false}, Case{"linear", ReliefMode::linear, false},
        Case{"depth", ReliefMode::depth, false}, Case{"bilateral", ReliefMode::gradient, true}}) {
    SCOPED_TRACE(c.name);
    BasReliefOptions o;
    o.mode = c.mode;
    o.bilateral = c.bilateral;
    ASSERT_TRUE(make_bas_relief(image, o));  // the same options without a cancel succeed
    o.cancel = cancelled_token();
    auto r = make_bas_relief(image, o);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::cancelled);
  }
}

TEST(CoreCancel, BadOptionsAreReportedBeforeCancellation) {
  BasReliefOptions o;
  o.sigma_px = -1;
  o.cancel = cancelled_token();
  auto r = make_bas_relief(testing_fixtures::dome_with_bumps(16, 16, false), o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::invalid_argument);
}

TEST(CoreCancel, PoissonSolveReturnsCancelled) {
  const int rows = 24, cols = 30;
  std::vector<float> div(static_cast<std::size_t>(rows) * cols, 0.0f);
  div[5] = 1.0f, div[400] = -1.0f;
  ASSERT_TRUE(solve_poisson_neumann(rows, cols, div));
  PoissonOptions o;
  o.cancel = cancelled_token();
  auto u = solve_poisson_neumann(rows, cols, div, o);
  ASSERT_FALSE(u);
  EXPECT_EQ(u.error().code, ErrorCode::cancelled);
}

TEST(CoreCancel, CancelDuringTheRunGivesTheWholeReliefOrCancelled) {
  const GrayImage image = testing_fixtures::dome_with_bumps(384, 384, true);
  BasReliefOptions plain;
  plain.threads = 2;
  auto reference = make_bas_relief(image, plain);
  ASSERT_TRUE(reference);
  int stopped = 0;
  for (int delay_us : {0, 200, 1000, 3000, 10000}) {
    BasReliefOptions o = plain;
    o.cancel = CancelToken{};
    std::jthread canceller([token = o.cancel, delay_us] {
      std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
      token.cancel();
    });
    auto r = make_bas_relief(image, o);
    if (r) {
      EXPECT_EQ(r->heights, reference->heights) << "delay " << delay_us << " us";
    } else {
      EXPECT_EQ(r.error().code, ErrorCode::cancelled);
      ++stopped;
    }
  }
  RecordProperty("cancelled_runs", stopped);
}

}  // namespace
}  // namespace basso
