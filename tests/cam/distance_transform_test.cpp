// The exact Euclidean distance transform used by waterline clearing, against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../../cam/src/strategy/distance_transform.h"

namespace basso::cam::detail {
namespace {

TEST(DistanceTransform, ExactAgainstBruteForce) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 30), cols = 1 + static_cast<int>(rng() % 30);
    std::vector<unsigned char> feature(static_cast<std::size_t>(rows) * cols);
    const unsigned density = 2 + rng() % 40;
    for (auto& f : feature) f = rng() % density == 0;
    const auto d = distance_transform(feature, rows, cols);
    bool any = false;
    for (auto f : feature) any = any || f;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        double best = 1e15;
        for (int rr = 0; rr < rows; ++rr)
          for (int cc = 0; cc < cols; ++cc)
            if (feature[static_cast<std::size_t>(rr) * cols + cc])
              best = std::min(best, std::hypot(rr - r, cc - c));
        if (!any)
          EXPECT_GE(d[static_cast<std::size_t>(r) * cols + c], 1e14);
        else
          EXPECT_NEAR(d[static_cast<std::size_t>(r) * cols + c], best, 1e-9) << r << " " << c;
      }
  }
}

}  // namespace
}  // namespace basso::cam::detail
