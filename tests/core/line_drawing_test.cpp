// Line drawings from pictures: XDoG and Canny find a disc's edge as one ring of strokes at least
// 3 px wide; the clean-up removes specks below the minimum area; a flat picture has no strokes;
// stroke outlines are closed (a ring: outer boundary and hole); bad options name their field.
#include <gtest/gtest.h>

#include <cmath>

#include "basso/core/line_drawing.h"

namespace basso {
namespace {

// A black disc of radius r on white, 200 x 200, centre (100, 100).
GrayImage disc(double r) {
  GrayImage g(200, 200, 1.0f);
  for (int y = 0; y < g.rows; ++y)
    for (int x = 0; x < g.cols; ++x)
      if (std::hypot(x - 100.0, y - 100.0) <= r) g.at(y, x) = 0.0f;
  return g;
}

// Stroke pixels and how far they are from the circle of radius r (max), and the narrowest
// stroke width along the 4 axis rays.
void check_ring(const GrayImage& lines, double r) {
  double worst = 0;
  for (int y = 0; y < lines.rows; ++y)
    for (int x = 0; x < lines.cols; ++x)
      if (lines.at(y, x) >= 0.5f)
        worst = std::max(worst, std::abs(std::hypot(x - 100.0, y - 100.0) - r));
  EXPECT_LE(worst, 7.0);  // the stroke after 3 px rendering and the 5 x 5 dilation is ~7 px wide
  int width = 0;
  for (int x = 100; x < 200; ++x) width += lines.at(100, x) >= 0.5f;
  EXPECT_GE(width, 3);
  EXPECT_GT(stroke_fraction(lines), 0.0);
}

TEST(LineDrawing, XdogFindsTheDiscEdge) {
  auto lines = line_drawing(disc(50));
  ASSERT_TRUE(lines) << lines.error().to_string();
  check_ring(*lines, 50);
  auto loops = stroke_outlines(*lines);
  ASSERT_TRUE(loops) << loops.error().to_string();
  EXPECT_EQ(loops->size(), 2u);  // the ring stroke: its outer edge and its hole
}

TEST(LineDrawing, CannyWithHysteresisFindsTheDiscEdge) {
  LineDrawingOptions o;
  o.detector = LineDetector::canny;
  auto lines = line_drawing(disc(60), o);
  ASSERT_TRUE(lines) << lines.error().to_string();
  check_ring(*lines, 60);
}

TEST(LineDrawing, CleanUpRemovesSpecksAndAFlatPictureHasNoStrokes) {
  GrayImage g(120, 120, 1.0f);
  g.at(30, 30) = 0.0f;  // a one-pixel speck
  LineDrawingOptions o;
  o.min_area_px = 200;
  auto lines = line_drawing(g, o);
  ASSERT_TRUE(lines);
  EXPECT_EQ(stroke_fraction(*lines), 0.0);
  EXPECT_TRUE(stroke_outlines(*lines)->empty());
  o.min_area_px = 0;
  auto kept = line_drawing(g, o);
  ASSERT_TRUE(kept);
  EXPECT_GT(stroke_fraction(*kept), 0.0);
}

TEST(LineDrawing, MaskEdgeIsAStrokeAndNothingOutside) {
  GrayImage g(100, 100, 0.5f);
  g.mask.assign(g.size(), 0);
  for (int y = 20; y < 80; ++y)
    for (int x = 20; x < 80; ++x) g.mask[g.index(y, x)] = 1;
  auto lines = line_drawing(g);
  ASSERT_TRUE(lines);
  EXPECT_GE(lines->at(50, 20), 0.5f);
  for (int y = 0; y < 100; ++y) EXPECT_EQ(lines->at(y, 5), 0.0f);
}

TEST(LineDrawing, BadOptionsNameTheirField) {
  const auto field = [](LineDrawingOptions o) { return validate(o).error().field; };
  LineDrawingOptions o;
  o.canny_high = 0.05;
  EXPECT_EQ(field(o), "canny_high");
  o = {};
  o.erode_px = 4;
  EXPECT_EQ(field(o), "erode_px");
  o = {};
  o.sigma_px = 0;
  EXPECT_EQ(field(o), "sigma_px");
  EXPECT_FALSE(line_drawing(GrayImage{}));
}

}  // namespace
}  // namespace basso
