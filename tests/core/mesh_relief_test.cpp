// Reliefs from meshes (Wang 2011 ch. 4): linear reduction (λ = 0, β = 1), analytic heights, view
// invariance, identical fields from every file format, fine detail versus linear scaling, the high
// relief's range, and every rejection.
#include "basso/core/mesh_relief.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "basso/core/mesh_io.h"
#include "support/mesh_fixtures.h"

namespace basso {
namespace {

Mesh clean(const Mesh& m) {
  auto c = clean_mesh(m, "test");
  EXPECT_TRUE(c.has_value());
  return c->mesh;
}

MeshReliefResult relief(const Mesh& m, MeshReliefOptions o) {
  auto r = make_mesh_relief(m, o);
  EXPECT_TRUE(r.has_value()) << r.error().to_string();
  return r ? *r : MeshReliefResult{};
}

// Standard deviation of h − blur(h) (3×3 box, twice) over samples whose 5×5 neighbourhood is all
// foreground, with h normalised to its own range: the relief's fine-detail energy.
double detail_energy(const Heightfield& f) {
  const HeightRange range = height_range(f);
  auto blur = [&](const std::vector<double>& in) {
    std::vector<double> out(in.size(), 0.0);
    for (int r = 1; r + 1 < f.rows; ++r)
      for (int c = 1; c + 1 < f.cols; ++c) {
        double s = 0;
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) s += in[f.index(r + dr, c + dc)];
        out[f.index(r, c)] = s / 9;
      }
    return out;
  };
  std::vector<double> h(f.size());
  for (std::size_t i = 0; i < f.size(); ++i)
    h[i] = (f.heights[i] - range.min) / (range.max - range.min);
  const std::vector<double> b = blur(blur(h));
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  for (int r = 2; r + 2 < f.rows; ++r)
    for (int c = 2; c + 2 < f.cols; ++c) {
      bool all = true;
      for (int dr = -2; dr <= 2 && all; ++dr)
        for (int dc = -2; dc <= 2 && all; ++dc) all = f.inside(r + dr, c + dc);
      if (!all) continue;
      const double d = h[f.index(r, c)] - b[f.index(r, c)];
      sum += d, sum2 += d * d, ++n;
    }
  return std::sqrt(sum2 / n - (sum / n) * (sum / n));
}

TEST(MeshRelief, LinearScalingAndAnalyticSphereHeights) {
  const Mesh sphere = clean(test::icosphere(5, 10.0));
  MeshReliefOptions o{.width_mm = 50, .pitch_mm = 0.25, .lambda = 0, .beta = 1, .depth_mm = 4};
  const MeshReliefResult r = relief(sphere, o);
  const Heightfield& f = r.field;
  EXPECT_EQ(f.cols, 201);
  EXPECT_NEAR(r.mm_per_unit, 2.5, 1e-3);
  const HeightRange range = height_range(f);
  EXPECT_FLOAT_EQ(range.max, 0.0f);
  EXPECT_NEAR(range.min, -4.0, 1e-5);
  // Linear: z = depth · (h − h_max) / (h_max − h_min) with h = sqrt(R² − ρ²) of the z-buffer.
  auto frame = make_view_frame({0, 0, 1});
  const ViewExtent e = view_extent(sphere.vertices, *frame);
  const DepthGrid grid{f.rows, f.cols, (e.u_max - e.u_min) / (f.cols - 1), e.u_min, e.v_min};
  const DepthBuffer d = render_depth(sphere.vertices, sphere.triangles, *frame, grid);
  float lo = 1e9f, hi = -1e9f;
  for (std::size_t i = 0; i < d.height.size(); ++i)
    if (d.triangle[i] >= 0) lo = std::min(lo, d.height[i]), hi = std::max(hi, d.height[i]);
  for (std::size_t i = 0; i < f.size(); ++i) {
    ASSERT_EQ(f.mask[i] != 0, d.triangle[i] >= 0);
    if (!f.mask[i]) {
      EXPECT_FLOAT_EQ(f.heights[i], -4.0f);
      continue;
    }
    EXPECT_NEAR(f.heights[i], 4.0 * (d.height[i] - hi) / (hi - lo), 1e-6 * 4);
    const double u = e.u_min + (i % f.cols) * grid.pitch, v = e.v_min + (i / f.cols) * grid.pitch;
    const double rho2 = u * u + v * v;
    if (rho2 < 81) {  // facets of level 5
      EXPECT_NEAR(d.height[i], std::sqrt(100 - rho2), 0.02);
    }
  }
}

TEST(MeshRelief, SameFieldFromStlObjPlyAndOff) {
  const Mesh bumpy = test::bumpy_sphere(64, 32, 0.03, 6);
  const MeshReliefOptions o{.width_mm = 40, .pitch_mm = 0.5};
  const Heightfield reference = relief(clean(bumpy), o).field;
  const std::pair<std::string, MeshFormat> files[] = {
      {test::stl_binary(bumpy), MeshFormat::stl},
      {test::stl_ascii(bumpy, "\tx"), MeshFormat::stl},
      {test::obj_text(bumpy), MeshFormat::obj},
      {test::off_text(bumpy), MeshFormat::off},
      {test::ply_bytes(bumpy, test::PlyEncoding::ascii), MeshFormat::ply},
      {test::ply_bytes(bumpy, test::PlyEncoding::big), MeshFormat::ply}};
  for (const auto& [bytes, format] : files) {
    auto m = parse_mesh(bytes, format, "m");
    ASSERT_TRUE(m.has_value()) << m.error().to_string();
    EXPECT_EQ(relief(clean(*m), o).field, reference) << to_string(format);
  }
}

TEST(MeshRelief, ViewInvariance) {
  const Mesh bumpy = clean(test::bumpy_sphere(160, 80, 0.02, 8));
  // A rotation R (axis (1, 2, 3), 50°) applied to the mesh, and the view and up rotated with it.
  const double a = 50 * std::numbers::pi / 180, n = std::sqrt(14.0);
  const double x = 1 / n, y = 2 / n, z = 3 / n, c = std::cos(a), s = std::sin(a), t = 1 - c;
  const double R[3][3] = {{t * x * x + c, t * x * y - s * z, t * x * z + s * y},
                          {t * x * y + s * z, t * y * y + c, t * y * z - s * x},
                          {t * x * z - s * y, t * y * z + s * x, t * z * z + c}};
  auto rot = [&](const Vec3d& v) {
    return Vec3d{R[0][0] * v[0] + R[0][1] * v[1] + R[0][2] * v[2],
                 R[1][0] * v[0] + R[1][1] * v[1] + R[1][2] * v[2],
                 R[2][0] * v[0] + R[2][1] * v[1] + R[2][2] * v[2]};
  };
  Mesh turned = bumpy;
  for (Vec3f& p : turned.vertices) {
    const Vec3d q = rot({p[0], p[1], p[2]});
    p = {static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2])};
  }
  for (const MeshReliefKind kind : {MeshReliefKind::bas, MeshReliefKind::high}) {
    const MeshReliefOptions o{.kind = kind, .width_mm = 60, .pitch_mm = 0.3};
    MeshReliefOptions ot = o;
    ot.view = rot({0, 0, 1});
    ot.up = rot({0, 1, 0});
    const MeshReliefResult a0 = relief(bumpy, o), a1 = relief(turned, ot);
    ASSERT_EQ(a0.field.rows, a1.field.rows);
    ASSERT_EQ(a0.field.cols, a1.field.cols);
    std::size_t both = 0, differ = 0;
    double worst = 0;
    for (std::size_t i = 0; i < a0.field.size(); ++i) {
      if (a0.field.mask[i] != a1.field.mask[i]) {
        ++differ;
        continue;
      }
      if (!a0.field.mask[i]) continue;
      ++both;
      worst = std::max(worst, std::abs(double(a0.field.heights[i]) - a1.field.heights[i]));
    }
    EXPECT_LT(differ, a0.field.cols) << "masks differ only at a few silhouette samples";
    EXPECT_LE(worst, 0.005 * a0.depth_mm);
    EXPECT_GT(both, 10000u);
  }
}

TEST(MeshRelief, BasReliefKeepsMoreFineDetailThanLinearScaling) {
  const Mesh bumpy = clean(test::bumpy_sphere(240, 120, 0.01, 20));
  const MeshReliefOptions bas{.width_mm = 80, .pitch_mm = 0.2, .depth_mm = 2};
  MeshReliefOptions linear = bas;
  linear.lambda = 0;
  linear.beta = 1;
  const double e_bas = detail_energy(relief(bumpy, bas).field),
               e_lin = detail_energy(relief(bumpy, linear).field);
  std::printf("fine-detail energy: bas relief %.3g, linear %.3g, ratio %.2f\n", e_bas, e_lin,
              e_bas / e_lin);
  EXPECT_GT(e_bas, 1.05 * e_lin);  // measured 1.12 (docs/relief.md)
}

TEST(MeshRelief, HighReliefRangeIsSfTimesTheModelDepth) {
  const Mesh sphere = clean(test::bumpy_sphere(200, 100, 0.01, 10));
  MeshReliefOptions flat{.width_mm = 50, .pitch_mm = 0.25, .lambda = 0, .beta = 1, .depth_mm = 1};
  const double model_depth = relief(sphere, flat).model_depth_mm;  // the unprocessed model
  // Radius 1.01 × 25 mm per unit, plus the bumps just below the equator that the view still sees.
  EXPECT_GT(model_depth, 25.0);
  EXPECT_LT(model_depth, 28.0);
  for (const double sf : {0.5, 0.6, 0.7}) {
    const MeshReliefResult r =
        relief(sphere, {.kind = MeshReliefKind::high, .width_mm = 50, .pitch_mm = 0.25, .sf = sf});
    const HeightRange range = height_range(r.field);
    EXPECT_NEAR(range.max - range.min, sf * model_depth, 0.01 * sf * model_depth) << sf;
    EXPECT_FLOAT_EQ(range.max, 0.0f);
  }
  const MeshReliefResult bas = relief(sphere, {.width_mm = 50, .pitch_mm = 0.25});
  EXPECT_NEAR(bas.depth_mm, 0.02 * model_depth, 0.01 * 0.02 * model_depth);
}

TEST(MeshRelief, GradientMethodThroughThePictureDepthMode) {
  const Mesh bumpy = clean(test::bumpy_sphere(96, 48, 0.02, 8));
  const MeshReliefResult r = relief(
      bumpy,
      {.method = MeshReliefMethod::gradient, .width_mm = 40, .pitch_mm = 0.25, .depth_mm = 3});
  const HeightRange range = height_range(r.field);
  EXPECT_NEAR(range.max, 0.0, 1e-4);
  EXPECT_NEAR(range.min, -3.0, 0.03);
  std::size_t fg = 0;
  for (std::size_t i = 0; i < r.field.size(); ++i) {
    fg += r.field.mask[i];
    if (!r.field.mask[i]) {
      EXPECT_FLOAT_EQ(r.field.heights[i], -3.0f);
    }
  }
  EXPECT_EQ(fg, r.foreground);
}

TEST(MeshRelief, ViewThatSeesNothingAndBadOptionsAreRefused) {
  Mesh square;
  square.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  auto edge_on = make_mesh_relief(square, {.view = {1, 0, 0}});
  ASSERT_FALSE(edge_on.has_value());
  EXPECT_NE(edge_on.error().message.find("the view sees nothing"), std::string::npos);
  auto flat = make_mesh_relief(square, {});
  ASSERT_FALSE(flat.has_value());  // seen face on: no depth to scale unless depth_mm is given
  EXPECT_NE(flat.error().message.find("flat along the view"), std::string::npos);
  auto plate = make_mesh_relief(square, {.depth_mm = 2});
  ASSERT_TRUE(plate.has_value());
  EXPECT_EQ(height_range(plate->field).max, 0.0f);
  EXPECT_FALSE(make_mesh_relief(Mesh{}, {}).has_value());

  const std::pair<MeshReliefOptions, const char*> bad[] = {
      {{.lambda = -1}, "lambda"},
      {{.lambda = NAN}, "lambda"},
      {{.beta = 0}, "beta"},
      {{.beta = 1.5}, "beta"},
      {{.a = 0}, "a"},
      {{.sf = -0.1}, "sf"},
      {{.depth_mm = -2}, "depth_mm"},
      {{.width_mm = 0}, "width_mm"},
      {{.width_mm = 10, .height_mm = 10}, "height_mm"},
      {{.pitch_mm = 0}, "pitch_mm"},
      {{.smoothing = 0}, "smoothing"},
      {{.view = {0, 0, 0}}, "view"},
      {{.up = Vec3d{0, 0, 1}}, "up"},
      {{.threads = -1}, "threads"}};
  for (const auto& [options, field] : bad) {
    auto r = make_mesh_relief(square, options);
    ASSERT_FALSE(r.has_value()) << field;
    EXPECT_EQ(r.error().code, ErrorCode::invalid_argument);
    EXPECT_EQ(r.error().field, field);
  }
  auto huge = make_mesh_relief(square, {.width_mm = 1000, .pitch_mm = 0.01, .depth_mm = 1});
  ASSERT_FALSE(huge.has_value());
  EXPECT_EQ(huge.error().code, ErrorCode::too_large);
}

// The 143 k-triangle bumpy sphere (143 360 triangles) as a binary STL soup: it welds back
// exactly into a closed mesh, and the default bas relief converges and spans its depth. (The
// 1 M-triangle one is in tests/bench/mesh_relief.cpp: minutes under the sanitizers.)
TEST(MeshRelief, BumpySphere143kWeldsClosedAndMakesARelief) {
  const std::pair<int, int> sizes[] = {{448, 161}};
  for (const auto& [nu, nv] : sizes) {
    const Mesh model = test::bumpy_sphere(nu, nv);
    ASSERT_EQ(model.triangles.size(), 2u * nu * (nv - 1));
    auto soup = parse_mesh(test::stl_binary(model), MeshFormat::stl, "bumpy.stl");
    ASSERT_TRUE(soup.has_value());
    auto c = clean_mesh(*soup, "bumpy.stl");
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(c->report.vertices, model.vertices.size());
    EXPECT_EQ(c->report.triangles, model.triangles.size());
    EXPECT_TRUE(c->report.closed());
    const MeshReliefResult r =
        relief(c->mesh, {.width_mm = 51.1, .pitch_mm = 0.1, .depth_mm = 1.5});
    EXPECT_EQ(r.field.cols, 512);
    EXPECT_GT(r.cg_iterations, 0);
    EXPECT_LT(r.cg_iterations, 500);
    const HeightRange range = height_range(r.field);
    EXPECT_FLOAT_EQ(range.max, 0.0f);
    EXPECT_NEAR(range.min, -1.5, 1e-5);
  }
}

}  // namespace
}  // namespace basso
