// Sunken reliefs. Engraved lines: background exactly 0, strokes at −d ± 1 %, carved-area fraction
// = stroke fraction ± 1 %. Smooth sunken relief of a sphere's depth map: every sample in
// [−h_max, 0], exactly 0 outside the figure, energies non-increasing, Pearson r >= 0.8 between
// the Lambertian renderings of relief and model, mean slope on strokes >= 2x elsewhere; bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "basso/core/line_drawing.h"
#include "basso/core/sunken_relief.h"

namespace basso {
namespace {

TEST(EngravedLineRelief, BackgroundIsExactlyZeroAndStrokesAtDepth) {
  GrayImage picture(160, 160, 1.0f);
  for (int y = 0; y < 160; ++y)
    for (int x = 0; x < 160; ++x)
      if (std::abs(std::hypot(x - 80.0, y - 80.0) - 40) < 10 || (x > 20 && x < 30))
        picture.at(y, x) = 0.0f;
  auto lines = line_drawing(picture);
  ASSERT_TRUE(lines);
  const double d = 1.5;
  auto relief = engraved_line_relief(*lines, d, 0.1);
  ASSERT_TRUE(relief) << relief.error().to_string();
  std::size_t carved = 0, deep = 0, strokes = 0;
  for (std::size_t i = 0; i < relief->size(); ++i) {
    const float z = relief->heights[i], l = lines->values[i];
    if (l == 0.0f) {
      EXPECT_EQ(z, 0.0f);
    }
    EXPECT_LE(z, 0.0f);
    if (l >= 0.99f) ++strokes, deep += std::abs(z + d) <= 0.01 * d;
    carved += z <= -d / 2;
  }
  EXPECT_EQ(deep, strokes);
  EXPECT_NEAR(static_cast<double>(carved) / relief->size(), stroke_fraction(*lines), 0.01);
  EXPECT_FALSE(engraved_line_relief(*lines, 0, 0.1));
  EXPECT_FALSE(engraved_line_relief(GrayImage{}, 1, 0.1));
}

struct Sphere {
  Heightfield depth;
  GrayImage lines;
};

// A sphere of radius 60 px seen from the front, 0.1 mm/px, depth in mm; the mask is its disc.
Sphere sphere() {
  Sphere s;
  s.depth = Heightfield(160, 200, 0.1, 0.0f);
  s.depth.mask.assign(s.depth.size(), 0);
  GrayImage picture(160, 200, 0.0f);
  picture.mask.assign(picture.size(), 0);
  for (int r = 0; r < 160; ++r)
    for (int c = 0; c < 200; ++c) {
      const double x = c - 100.0, y = r - 80.0, q = 60 * 60 - x * x - y * y;
      if (q <= 0) continue;
      s.depth.at(r, c) = static_cast<float>(0.1 * std::sqrt(q));
      s.depth.mask[s.depth.index(r, c)] = 1;
      picture.at(r, c) = static_cast<float>(std::sqrt(q) / 60);
      picture.mask[picture.index(r, c)] = 1;
    }
  // A feature line across the sphere, drawn into the picture.
  for (int r = 60; r < 100; ++r) picture.at(r, 100) = 0.0f;
  LineDrawingOptions o;
  o.detector = LineDetector::canny;
  s.lines = *line_drawing(picture, o);
  return s;
}

double pearson(const std::vector<float>& a, const std::vector<float>& b,
               const std::vector<std::uint8_t>& m) {
  double sa = 0, sb = 0, n = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (m[i]) sa += a[i], sb += b[i], ++n;
  sa /= n, sb /= n;
  double num = 0, da = 0, db = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (m[i])
      num += (a[i] - sa) * (b[i] - sb), da += (a[i] - sa) * (a[i] - sa),
          db += (b[i] - sb) * (b[i] - sb);
  return num / std::sqrt(da * db);
}

TEST(SmoothSunkenRelief, SphereStaysInTheBoxAndShadesLikeTheModel) {
  const Sphere s = sphere();
  SunkenReliefOptions o;
  o.depth_mm = 2.0;
  std::vector<double> logged;
  o.log = [&](int, const SunkenEnergies& e) { logged.push_back(e.total); };
  auto out = smooth_sunken_relief(s.depth, s.lines, o);
  ASSERT_TRUE(out) << out.error().to_string();
  const Heightfield& h = out->relief;
  for (std::size_t i = 0; i < h.size(); ++i) {
    EXPECT_LE(h.heights[i], 0.0f);
    EXPECT_GE(h.heights[i], -2.0f - 1e-6f);
    if (!s.depth.mask[i]) {
      EXPECT_EQ(h.heights[i], 0.0f);
    }
  }
  ASSERT_EQ(logged.size(), static_cast<std::size_t>(o.outer_steps));
  double previous = out->initial.total;
  for (double e : logged) EXPECT_LE(e, previous), previous = e;
  EXPECT_LT(logged.back(), out->initial.total);

  // Compare the renderings inside the figure, away from its rim (one stroke width).
  std::vector<std::uint8_t> core = s.depth.mask;
  for (int r = 0; r < h.rows; ++r)
    for (int c = 0; c < h.cols; ++c)
      if (std::hypot(c - 100.0, r - 80.0) > 55) core[h.index(r, c)] = 0;
  const double r = pearson(lambert_shading(h, 315, 45), lambert_shading(s.depth, 315, 45), core);
  EXPECT_GE(r, 0.8);

  double on = 0, n_on = 0, off = 0, n_off = 0;
  for (int y = 0; y + 1 < h.rows; ++y)
    for (int x = 0; x + 1 < h.cols; ++x) {
      const std::size_t i = h.index(y, x);
      if (!s.depth.mask[i] || !s.depth.mask[i + 1] || !s.depth.mask[i + h.cols]) continue;
      const double slope =
          std::hypot(h.heights[i + 1] - h.heights[i], h.heights[i + h.cols] - h.heights[i]) /
          h.pitch_mm;
      if (s.lines.values[i] >= 0.5f)
        on += slope, ++n_on;
      else
        off += slope, ++n_off;
    }
  EXPECT_GE(on / n_on, 2 * off / n_off);
}

TEST(SmoothSunkenRelief, BadInputIsAClearError) {
  Heightfield empty_figure(10, 10, 0.1, 0.0f);
  empty_figure.mask.assign(empty_figure.size(), 0);
  auto a = smooth_sunken_relief(empty_figure, GrayImage(10, 10));
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find("no figure"), std::string::npos);
  auto b = smooth_sunken_relief(Heightfield(10, 10, 0.1), GrayImage(10, 12));
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("size"), std::string::npos);
  SunkenReliefOptions o;
  o.beta = 0;
  EXPECT_EQ(validate(o).error().field, "beta");
}

}  // namespace
}  // namespace basso
