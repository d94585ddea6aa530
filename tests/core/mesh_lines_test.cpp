// Line drawings from meshes (mesh_lines.h): a cube's 12 creases and its silhouette, hidden lines
// dropped by the z-buffer, a sphere's occluding circle of radius R ± 1 px and no suggestive
// contours, a torus along its axis with occluding circles at R ± r, a Gaussian bump's suggestive
// ring at r = σ ± 2 px, the drawing through the sunken reliefs, and every rejection.
#include "basso/core/mesh_lines.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "basso/core/sunken_relief.h"
#include "support/mesh_fixtures.h"

namespace basso {
namespace {

MeshLineDrawing draw(const Mesh& m, const MeshLineOptions& o) {
  auto d = mesh_line_drawing(m, o);
  EXPECT_TRUE(d.has_value()) << d.error().to_string();
  return d ? *d : MeshLineDrawing{};
}

std::size_t kind(MeshLineKind k) { return static_cast<std::size_t>(k); }

// Model-space (u, v) of a drawing's pixel, for a view with the default frame: the grid's origin is
// the projected minimum less the margin.
struct PixelScale {
  double unit_per_px, u0, v0;
  double u(double x) const { return u0 + x * unit_per_px; }
  double v(double y) const { return v0 + y * unit_per_px; }
};
PixelScale scale_of(const MeshLineDrawing& d, const MeshLineOptions& o, double u_min,
                    double v_min) {
  const double per_px = d.depth.pitch_mm / d.mm_per_unit;
  return {per_px, u_min - o.margin_px * per_px, v_min - o.margin_px * per_px};
}

TEST(MeshLines, CubeHasTwelveCreasesAndNoDiagonals) {
  MeshLineOptions o;
  o.contours = false, o.suggestive = false, o.width_mm = 20;
  const MeshLineDrawing d = draw(test::box({0, 0, 0}, {1, 1, 1}), o);
  EXPECT_EQ(d.found[kind(MeshLineKind::crease)], 12u);
  o.crease_angle_deg = 95;  // every dihedral angle of a cube is 90°
  o.suggestive = true;      // flat faces: κ_r = 0 everywhere, no zero crossing with D_w κ_r > 0
  const MeshLineDrawing none = draw(test::box({0, 0, 0}, {1, 1, 1}), o);
  EXPECT_EQ(none.found[kind(MeshLineKind::crease)], 0u);
  EXPECT_EQ(none.found[kind(MeshLineKind::suggestive)], 0u);
  EXPECT_TRUE(none.segments.empty());
}

TEST(MeshLines, CubeFromACornerShowsItsSilhouetteAndDropsTheHiddenEdges) {
  MeshLineOptions o;
  o.view = {1, 1, 1}, o.width_mm = 30, o.pitch_mm = 0.1;
  const Mesh cube = test::box({0, 0, 0}, {1, 1, 1});
  const MeshLineDrawing d = draw(cube, o);
  // Seen from (1,1,1): 6 silhouette edges (front against back faces) and 6 creases, of which the
  // 3 meeting at the far corner (0,0,0) are hidden.
  EXPECT_EQ(d.found[kind(MeshLineKind::contour)], 6u);
  EXPECT_EQ(d.found[kind(MeshLineKind::crease)], 6u);
  auto frame = make_view_frame(o.view);
  ASSERT_TRUE(frame);
  const ViewExtent e = view_extent(cube.vertices, *frame);
  const PixelScale s = scale_of(d, o, e.u_min, e.v_min);
  auto ink_at = [&](Vec3d p) {  // ink at the projection of a model point
    const double u = p[0] * frame->right[0] + p[1] * frame->right[1] + p[2] * frame->right[2];
    const double v = p[0] * frame->up[0] + p[1] * frame->up[1] + p[2] * frame->up[2];
    const int c = static_cast<int>(std::lround((u - s.u0) / s.unit_per_px));
    const int r = static_cast<int>(std::lround((v - s.v0) / s.unit_per_px));
    return d.lines.at(r, c);
  };
  // Points a third of the way along each edge from (1,1,1) (visible) and from (0,0,0) (hidden:
  // they project inside the hexagon, away from every visible edge).
  for (const Vec3d& far : std::vector<Vec3d>{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}) {
    // (1,1,1) − far/3 lies on the edge from (1,1,1) to (1,1,1) − far.
    EXPECT_GE(ink_at({1 - far[0] / 3, 1 - far[1] / 3, 1 - far[2] / 3}), 0.5f);
    EXPECT_EQ(ink_at({far[0] / 3, far[1] / 3, far[2] / 3}), 0.0f);
  }
  // The silhouette hexagon is drawn whole: its 6 edges are visible.
  EXPECT_EQ(d.shown[kind(MeshLineKind::contour)], 6u);
}

TEST(MeshLines, ABoxBehindABiggerBoxIsHidden) {
  Mesh scene = test::box({0, 0, 0}, {1, 1, 1});
  const Mesh back = test::box({0.3f, 0.3f, -2}, {0.7f, 0.7f, -1});
  const auto base = static_cast<std::uint32_t>(scene.vertices.size());
  scene.vertices.insert(scene.vertices.end(), back.vertices.begin(), back.vertices.end());
  for (Triangle t : back.triangles)
    scene.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  MeshLineOptions o;
  o.width_mm = 20, o.pitch_mm = 0.1, o.suggestive = false;
  const MeshLineDrawing d = draw(scene, o);
  // The front box's top outline: 4 contours (top face front, sides edge-on count as back).
  // Every visible piece lies on the front box's outline, none inside it.
  ASSERT_FALSE(d.segments.empty());
  const double lo = o.margin_px, hi = o.margin_px + 200;  // the unit square spans 200 px
  for (const MeshLineSegment& seg : d.segments) {
    const double x = 0.5 * (seg.a.x + seg.b.x), y = 0.5 * (seg.a.y + seg.b.y);
    const bool on_outline = std::abs(x - lo) < 1 || std::abs(x - hi) < 1 || std::abs(y - lo) < 1 ||
                            std::abs(y - hi) < 1;
    EXPECT_TRUE(on_outline) << x << ", " << y;
  }
  EXPECT_GE(d.found[kind(MeshLineKind::contour)] + d.found[kind(MeshLineKind::crease)], 16u);
}

TEST(MeshLines, SphereHasOneOccludingCircleOfItsRadiusAndNoSuggestiveContours) {
  const double R = 1.0;
  for (const Vec3d& view : std::vector<Vec3d>{{0, 0, 1}, {0.3, -0.5, 0.8}, {-1, 0.2, 0.1}}) {
    MeshLineOptions o;
    o.view = view, o.width_mm = 40, o.pitch_mm = 0.1;
    const MeshLineDrawing d = draw(test::icosphere(4, R), o);
    EXPECT_EQ(d.found[kind(MeshLineKind::suggestive)], 0u);
    EXPECT_EQ(d.found[kind(MeshLineKind::crease)], 0u);
    ASSERT_GT(d.shown[kind(MeshLineKind::contour)], 20u);
    double cx = 0, cy = 0;
    for (const MeshLineSegment& s : d.segments) cx += s.a.x + s.b.x, cy += s.a.y + s.b.y;
    cx /= 2.0 * d.segments.size(), cy /= 2.0 * d.segments.size();
    const double r_px = R * d.mm_per_unit / d.depth.pitch_mm;
    for (const MeshLineSegment& s : d.segments)
      for (const PixelPoint& p : {s.a, s.b})
        EXPECT_NEAR(std::hypot(p.x - cx, p.y - cy), r_px, 1.0) << view[0] << " " << view[1];
  }
}

TEST(MeshLines, TorusAlongItsAxisHasOccludingCirclesAtBothEquators) {
  const double R = 2.0, r = 0.6;
  MeshLineOptions o;
  o.width_mm = 52, o.pitch_mm = 0.1, o.suggestive = false;
  const MeshLineDrawing d = draw(test::torus(R, r, 128, 48), o);
  const double px_per_unit = d.mm_per_unit / d.depth.pitch_mm;
  const double c = o.margin_px + (R + r) * px_per_unit;  // the axis, in pixels
  std::size_t outer = 0, inner = 0;
  for (const MeshLineSegment& s : d.segments) {
    ASSERT_EQ(s.kind, MeshLineKind::contour);
    for (const PixelPoint& p : {s.a, s.b}) {
      const double rho = std::hypot(p.x - c, p.y - c) / px_per_unit;
      const bool at_outer = std::abs(rho - (R + r)) * px_per_unit <= 1.0;
      const bool at_inner = std::abs(rho - (R - r)) * px_per_unit <= 1.0;
      EXPECT_TRUE(at_outer || at_inner) << rho;
      outer += at_outer, inner += at_inner;
    }
  }
  EXPECT_GT(outer, 100u);
  EXPECT_GT(inner, 100u);
}

// z = A exp(−r²/2σ²) on a regular grid over [−1, 1]².
Mesh gaussian_bump(int n, double a, double sigma) {
  Mesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double x = -1 + 2.0 * j / n, y = -1 + 2.0 * i / n;
      m.vertices.push_back(
          {static_cast<float>(x), static_cast<float>(y),
           static_cast<float>(a * std::exp(-(x * x + y * y) / (2 * sigma * sigma)))});
    }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  return m;
}

TEST(MeshLines, GaussianBumpFromAboveHasOneSuggestiveRingAtSigma) {
  const double sigma = 0.3;
  MeshLineOptions o;
  o.width_mm = 20, o.pitch_mm = 0.1, o.contours = false, o.creases = false;
  const MeshLineDrawing d = draw(gaussian_bump(160, 0.3, sigma), o);
  ASSERT_GT(d.shown[kind(MeshLineKind::suggestive)], 50u)
      << d.found[kind(MeshLineKind::suggestive)] << " found, median edge " << d.median_edge;
  const double px_per_unit = d.mm_per_unit / d.depth.pitch_mm;
  const double c = o.margin_px + 1.0 * px_per_unit;
  std::vector<int> bins(36, 0);
  for (const MeshLineSegment& s : d.segments)
    for (const PixelPoint& p : {s.a, s.b}) {
      EXPECT_NEAR(std::hypot(p.x - c, p.y - c), sigma * px_per_unit, 2.0);
      const double angle = std::atan2(p.y - c, p.x - c) + std::numbers::pi;
      ++bins[std::min(35, static_cast<int>(angle / (2 * std::numbers::pi) * 36))];
    }
  for (int b : bins) EXPECT_GT(b, 0);  // a whole ring
}

TEST(MeshLines, DrawingFeedsTheSunkenReliefs) {
  MeshLineOptions o;
  o.view = {1, 1, 1}, o.width_mm = 20, o.pitch_mm = 0.2;
  const MeshLineDrawing d = draw(test::box({0, 0, 0}, {1, 1, 1}), o);
  auto engraved = engraved_line_relief(d.lines, 1.5, d.depth.pitch_mm);
  ASSERT_TRUE(engraved) << engraved.error().to_string();
  std::size_t carved = 0;
  for (float z : engraved->heights) {
    EXPECT_LE(z, 0.0f);
    EXPECT_GE(z, -1.5f - 1e-6f);
    carved += z < 0;
  }
  EXPECT_GT(carved, 100u);
  auto outlines = stroke_outlines(d.lines);
  ASSERT_TRUE(outlines) << outlines.error().to_string();
  EXPECT_FALSE(outlines->empty());
  SunkenReliefOptions so;
  so.depth_mm = 2;
  auto smooth = smooth_sunken_relief(d.depth, d.lines, so);
  ASSERT_TRUE(smooth) << smooth.error().to_string();
  for (std::size_t i = 0; i < smooth->relief.size(); ++i) {
    EXPECT_LE(smooth->relief.heights[i], 1e-6f);
    EXPECT_GE(smooth->relief.heights[i], -2.0f - 1e-4f);
    if (!d.depth.mask[i]) {
      EXPECT_EQ(smooth->relief.heights[i], 0.0f);
    }
  }
}

double pearson(const std::vector<float>& a, const std::vector<float>& b,
               const std::vector<std::uint8_t>& keep) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, n = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (keep[i]) {
      sa += a[i], sb += b[i], saa += a[i] * a[i], sbb += b[i] * b[i], sab += a[i] * b[i], ++n;
    }
  const double cov = sab / n - sa / n * sb / n;
  return cov / std::sqrt((saa / n - sa / n * sa / n) * (sbb / n - sb / n * sb / n));
}

// The smooth sunken relief of a model's drawing on a grid of prime size (211 × 211: the PCG's DCT
// preconditioner runs on a zero-padded 216 × 216 grid): in the box, energies non-increasing, and
// shaded like the model.
TEST(MeshLines, SmoothSunkenOfASphereOnAPrimeSizedGrid) {
  MeshLineOptions o;
  o.width_mm = 20.2, o.pitch_mm = 0.1;
  const MeshLineDrawing d = draw(test::icosphere(4), o);
  ASSERT_EQ(d.depth.cols, 211);
  ASSERT_EQ(d.depth.rows, 211);
  SunkenReliefOptions so;
  so.depth_mm = 2;
  std::vector<double> logged;
  so.log = [&](int, const SunkenEnergies& e) { logged.push_back(e.total); };
  auto out = smooth_sunken_relief(d.depth, d.lines, so);
  ASSERT_TRUE(out) << out.error().to_string();
  double previous = out->initial.total;
  for (double e : logged) EXPECT_LE(e, previous), previous = e;
  EXPECT_LT(logged.back(), 0.9 * out->initial.total);
  const Heightfield& h = out->relief;
  std::vector<std::uint8_t> core(h.size(), 0);
  for (int r = 0; r < h.rows; ++r)
    for (int c = 0; c < h.cols; ++c) {
      EXPECT_LE(h.at(r, c), 0.0f);
      EXPECT_GE(h.at(r, c), -2.0f - 1e-6f);
      core[h.index(r, c)] = std::hypot(c - 105.0, r - 105.0) < 80;
    }
  EXPECT_GE(pearson(lambert_shading(h, 315, 45), lambert_shading(d.depth, 315, 45), core), 0.8);
}

// §5.3.4: Laplacian smoothing before extraction removes the suggestive contours that noise makes.
TEST(MeshLines, SmoothingRemovesNoiseSuggestiveContours) {
  Mesh noisy = test::icosphere(4);
  std::uint32_t seed = 12345;
  for (Vec3f& p : noisy.vertices) {
    seed = seed * 1664525u + 1013904223u;
    const float s = 1.0f + 0.05f * (static_cast<float>(seed >> 8) / 16777216.0f - 0.5f);
    for (float& x : p) x *= s;
  }
  MeshLineOptions o;
  o.width_mm = 30, o.contours = false, o.creases = false;
  o.suggestive_threshold = 0;  // every zero crossing with D_w κ_r > 0
  const std::size_t raw = draw(noisy, o).found[kind(MeshLineKind::suggestive)];
  o.smoothing_passes = 10;
  const std::size_t smoothed = draw(noisy, o).found[kind(MeshLineKind::suggestive)];
  EXPECT_GT(raw, 20u);
  EXPECT_LT(smoothed, raw / 4) << raw;
}

TEST(MeshLines, BadInputIsAClearError) {
  const Mesh cube = test::box({0, 0, 0}, {1, 1, 1});
  EXPECT_EQ(mesh_line_drawing(Mesh{}).error().code, ErrorCode::bad_format);
  Mesh flat;  // a square in the xy plane, seen edge-on from +x
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  flat.triangles = {{0, 1, 2}, {0, 2, 3}};
  MeshLineOptions side;
  side.view = {1, 0, 0};
  auto r = mesh_line_drawing(flat, side);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::bad_format);
  EXPECT_NE(r.error().message.find("sees nothing"), std::string::npos);
  auto rejects = [&](auto change, const char* field) {
    MeshLineOptions o;
    change(o);
    auto e = mesh_line_drawing(cube, o);
    ASSERT_FALSE(e) << field;
    EXPECT_EQ(e.error().code, ErrorCode::invalid_argument) << field;
    EXPECT_EQ(e.error().field, field);
  };
  rejects([](MeshLineOptions& o) { o.crease_angle_deg = 0; }, "crease_angle_deg");
  rejects([](MeshLineOptions& o) { o.crease_angle_deg = 180; }, "crease_angle_deg");
  rejects([](MeshLineOptions& o) { o.pitch_mm = -1; }, "pitch_mm");
  rejects([](MeshLineOptions& o) { o.stroke_width_px = 0.5; }, "stroke_width_px");
  rejects([](MeshLineOptions& o) { o.suggestive_threshold = NAN; }, "suggestive_threshold");
  rejects([](MeshLineOptions& o) { o.smoothing_passes = -1; }, "smoothing_passes");
  rejects([](MeshLineOptions& o) { o.height_mm = 10; }, "height_mm");
  rejects([](MeshLineOptions& o) { o.contours = o.creases = o.suggestive = false; }, "contours");
  rejects([](MeshLineOptions& o) { o.view = {0, 0, 0}; }, "view");
  MeshLineOptions huge;
  huge.pitch_mm = 1e-4;
  EXPECT_EQ(mesh_line_drawing(cube, huge).error().code, ErrorCode::too_large);
}

}  // namespace
}  // namespace basso
