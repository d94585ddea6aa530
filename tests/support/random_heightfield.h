#pragma once
// A heightfield of independent uniform random heights in [-depth_mm, 0] (and, when asked, a
// random mask with about 2/3 of the samples inside): white noise, the hardest case for encoders
// and meshers. Deterministic for a seed.

#include <random>

#include "basso/core/heightfield.h"

namespace basso::test {

struct RandomHeightfieldSpec {
  double pitch_mm = 0.25;    // sample spacing, mm
  double origin_x_mm = 0.0;  // position of sample (0, 0), mm
  double origin_y_mm = 0.0;
  float depth_mm = 3.0f;  // heights are drawn from [-depth_mm, 0]
  bool mask = false;      // draw a mask too (inside = 1 with probability 2/3)
};

inline Heightfield random_heightfield(int rows, int cols, unsigned seed,
                                      const RandomHeightfieldSpec& spec) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> z(-spec.depth_mm, 0.0f);
  Heightfield f(rows, cols, spec.pitch_mm);
  f.origin_x_mm = spec.origin_x_mm;
  f.origin_y_mm = spec.origin_y_mm;
  for (float& h : f.heights) h = z(rng);
  if (spec.mask) {
    f.mask.resize(f.size());
    for (auto& m : f.mask) m = rng() % 3 != 0;
  }
  return f;
}

}  // namespace basso::test
