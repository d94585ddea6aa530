// SVG path data: lines, H/V, relative commands, packed numbers and flags, arcs on their circle
// within the tolerance, cubics, documents with several <path>s, and clear errors with columns.
#include <gtest/gtest.h>

#include <cmath>

#include "basso/cam/strategy/svg_path.h"

namespace basso::cam {
namespace {

TEST(SvgPath, LinesAndRelativeCommandsWithPackedNumbers) {
  auto p = parse_svg_path("M0,0 h20v-10H0z m1-1l.5.5-1e1+2Z", {.flip_y = false});
  ASSERT_TRUE(p) << p.error().to_string();
  ASSERT_EQ(p->size(), 2u);
  const std::vector<Point2> first{{0, 0}, {20, 0}, {20, -10}, {0, -10}};
  EXPECT_EQ((*p)[0].points, first);
  EXPECT_TRUE((*p)[0].closed);
  // m after z is relative to the closed subpath's start (0, 0).
  const std::vector<Point2> second{{1, -1}, {1.5, -0.5}, {-8.5, 1.5}};
  EXPECT_EQ((*p)[1].points, second);
  EXPECT_EQ((*p)[1].column, 17);
}

TEST(SvgPath, ArcsLieOnTheirCircleWithinTheTolerance) {
  // A full circle of radius 6 from two half arcs; y flipped (SVG y down).
  auto p = parse_svg_path("M -6 0 A 6 6 0 0 1 6 0 A 6 6 0 1 1 -6 0 Z", {.tolerance_mm = 0.001});
  ASSERT_TRUE(p) << p.error().to_string();
  const auto& pts = (*p)[0].points;
  ASSERT_GT(pts.size(), 100u);
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    EXPECT_NEAR(std::hypot(pts[i].x, pts[i].y), 6.0, 1e-9);
    const double mx = (pts[i].x + pts[i + 1].x) / 2, my = (pts[i].y + pts[i + 1].y) / 2;
    EXPECT_LE(6.0 - std::hypot(mx, my), 0.001 + 1e-12);  // chord sagitta
  }
  // Sweep flag 1 in SVG (y down) is clockwise on screen: the first half passes through y = -6
  // in SVG coordinates, +6 after the flip.
  double top = -1e9;
  for (std::size_t i = 0; i < pts.size() / 2; ++i) top = std::max(top, pts[i].y);
  EXPECT_NEAR(top, 6.0, 1e-3);
  // Radii too small are scaled up (F.6.6): a half circle through both ends.
  auto small = parse_svg_path("M0 0 A1 1 0 0 0 10 0", {.flip_y = false});
  ASSERT_TRUE(small);
  for (const auto& q : (*small)[0].points) EXPECT_NEAR(std::hypot(q.x - 5, q.y), 5.0, 1e-9);
}

TEST(SvgPath, CubicEndsAtItsEndPointAndStaysInItsHull) {
  auto p = parse_svg_path("M0 0 C 0 10 10 10 10 0", {.flip_y = false});
  ASSERT_TRUE(p);
  const auto& pts = (*p)[0].points;
  EXPECT_EQ(pts.back(), (Point2{10, 0}));
  for (const auto& q : pts) EXPECT_LE(q.y, 7.5 + 1e-9);  // the curve's top is 3/4 of the controls'
}

TEST(SvgPath, ErrorsNameTheColumn) {
  auto a = parse_svg_path("M 0 0 L 1");
  ASSERT_FALSE(a);
  EXPECT_EQ(a.error().code, ErrorCode::parse_error);
  EXPECT_EQ(a.error().column, 10);
  EXPECT_NE(a.error().message.find("expected a number after 'L'"), std::string::npos);
  auto b = parse_svg_path("M 0 0 Q 1 1 2 2");
  ASSERT_FALSE(b);
  EXPECT_EQ(b.error().code, ErrorCode::unsupported);
  auto c = parse_svg_path("L 1 1");
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("start with M"), std::string::npos);
  auto d = parse_svg_path("M 0 0 A 1 1 0 2 0 3 3");
  ASSERT_FALSE(d);
  EXPECT_NE(d.error().message.find("arc flag"), std::string::npos);
  EXPECT_FALSE(parse_svg_path("M 0 0 X 1"));
}

TEST(SvgPath, DocumentPathsAndOpenSubpathIsAClearError) {
  const std::string svg =
      "<svg xmlns=\"http://www.w3.org/2000/svg\">\n"
      "  <path id=\"a\" d=\"M0 0 H10 V10 H0 Z\"/>\n"
      "  <path d='M20 0 h5 v5 h-5 z'/>\n"
      "</svg>\n";
  auto doc = parse_svg_document(svg, "sign.svg");
  ASSERT_TRUE(doc) << doc.error().to_string();
  ASSERT_EQ(doc->size(), 2u);
  auto outline = outline_of_subpaths(*doc, "sign.svg");
  ASSERT_TRUE(outline) << outline.error().to_string();
  EXPECT_EQ(outline->loops.size(), 2u);
  EXPECT_EQ(outline->loops[0].size(), 4u);

  auto open = parse_svg_document("<svg>\n<path d=\"M0 0 L10 0 L10 10\"/></svg>", "open.svg");
  ASSERT_TRUE(open);
  auto bad = outline_of_subpaths(*open, "open.svg");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::invalid_argument);
  EXPECT_NE(bad.error().message.find("is open"), std::string::npos) << bad.error().message;
  EXPECT_EQ(bad.error().file, "open.svg");

  auto broken = parse_svg_document("<svg>\n<path d=\"M0 0 L10\"/></svg>", "broken.svg");
  ASSERT_FALSE(broken);
  EXPECT_EQ(broken.error().line, 2);
  EXPECT_EQ(broken.error().column, 18);  // where the number was expected
  EXPECT_FALSE(parse_svg_document("<svg></svg>"));
}

}  // namespace
}  // namespace basso::cam
