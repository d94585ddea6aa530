// Welding and topology counts, cotangent smoothing, and the z-buffer against analytic surfaces and
// a brute-force oracle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "basso/base/parallel.h"
#include "basso/core/mesh_clean.h"
#include "basso/core/mesh_smooth.h"
#include "basso/core/zbuffer.h"
#include "support/mesh_fixtures.h"

namespace basso {
namespace {

Mesh soup(const Mesh& m) {  // every triangle with its own three vertices (what STL gives)
  Mesh s;
  for (const Triangle& t : m.triangles) {
    const auto base = static_cast<std::uint32_t>(s.vertices.size());
    for (std::uint32_t i : t) s.vertices.push_back(m.vertices[i]);
    s.triangles.push_back({base, base + 1, base + 2});
  }
  return s;
}

TEST(MeshClean, WeldsASoupBackIntoAClosedMesh) {
  const Mesh ico = test::icosphere(3);
  auto c = clean_mesh(soup(ico), "ico");
  ASSERT_TRUE(c.has_value()) << c.error().to_string();
  const MeshReport& r = c->report;
  EXPECT_EQ(r.input_vertices, 3 * ico.triangles.size());
  EXPECT_EQ(r.vertices, ico.vertices.size());
  EXPECT_EQ(r.welded_vertices, r.input_vertices - ico.vertices.size());
  EXPECT_EQ(r.triangles, ico.triangles.size());
  EXPECT_EQ(r.edges, 3 * ico.triangles.size() / 2);
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.boundary_loops, 0u);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_TRUE(r.closed());
}

TEST(MeshClean, WeldsWithinTheToleranceOnly) {
  Mesh s = soup(test::icosphere(2));
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> jitter(-2e-7f, 2e-7f);  // diagonal 2: well inside 1e-6 × 2
  for (Vec3f& v : s.vertices)
    for (float& x : v) x += jitter(rng);
  auto c = clean_mesh(s, "jittered");
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->report.vertices, test::icosphere(2).vertices.size());
  EXPECT_TRUE(c->report.closed());
  auto exact = clean_mesh(s, "jittered", {.weld_tolerance = 0});
  ASSERT_TRUE(exact.has_value());
  EXPECT_GT(exact->report.vertices, c->report.vertices);
  EXPECT_GT(exact->report.boundary_edges, 0u);
}

// The weld's rule by brute force: distinct bit patterns in order of first occurrence, then each
// one merged into the smallest earlier kept point within tol (O(n²)); triangles with a repeated
// corner dropped, vertices numbered by first use.
Mesh brute_force_clean(const Mesh& m, double tol) {
  std::vector<Vec3f> unique;
  std::vector<std::uint32_t> exact;
  for (const Vec3f& v : m.vertices) {
    auto key = [](Vec3f p) {
      for (float& x : p) x = x == 0.0f ? 0.0f : x;
      return p;
    };
    const auto at = std::find(unique.begin(), unique.end(), key(v));
    exact.push_back(static_cast<std::uint32_t>(at - unique.begin()));
    if (at == unique.end()) unique.push_back(key(v));
  }
  std::vector<std::uint32_t> near(unique.size());
  for (std::size_t i = 0; i < unique.size(); ++i) {
    near[i] = static_cast<std::uint32_t>(i);
    for (std::size_t j = 0; j < i; ++j) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k)
        d2 += (double(unique[i][k]) - unique[j][k]) * (double(unique[i][k]) - unique[j][k]);
      if (near[j] == j && d2 <= tol * tol) {
        near[i] = static_cast<std::uint32_t>(j);
        break;
      }
    }
  }
  Mesh out;
  std::vector<std::uint32_t> index(unique.size(), 0xFFFFFFFFu);
  for (const Triangle& t : m.triangles) {
    Triangle w{near[exact[t[0]]], near[exact[t[1]]], near[exact[t[2]]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
    const Vec3f &a = unique[w[0]], &b = unique[w[1]], &c = unique[w[2]];
    double cross = 0;  // |(b − a) × (c − a)|², zero for collinear corners
    for (int k = 0; k < 3; ++k) {
      const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
      const double x = (double(b[k1]) - a[k1]) * (double(c[k2]) - a[k2]) -
                       (double(b[k2]) - a[k2]) * (double(c[k1]) - a[k1]);
      cross += x * x;
    }
    if (cross == 0) continue;
    for (std::uint32_t& i : w) {
      if (index[i] == 0xFFFFFFFFu) {
        index[i] = static_cast<std::uint32_t>(out.vertices.size());
        out.vertices.push_back(unique[i]);
      }
      i = index[i];
    }
    out.triangles.push_back(w);
  }
  return out;
}

// Regression for the parallel weld: the same output whatever the thread count, and the serial
// rule's output (brute force), on a soup with exact repeats, ±0, near-duplicates and chains of
// near-duplicates (a within tol of b within tol of c, a and c farther apart).
TEST(MeshClean, ParallelWeldMatchesBruteForceForEveryThreadCount) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> coord(-1, 1);
  std::uniform_int_distribution<int> pick(0, 399);
  std::vector<Vec3f> points(400);
  for (Vec3f& p : points) p = {coord(rng), coord(rng), coord(rng)};
  points[0] = {0.0f, -0.0f, 0.5f};
  points[1] = {-0.0f, 0.0f, 0.5f};
  const double step = 0.6e-3 * 2 * std::numbers::sqrt3;  // 0.6 tol (weld_tolerance 1e-3)
  for (int k = 0; k < 60; ++k) {                         // chains along x in steps of 0.6 tol
    Vec3f p = points[static_cast<std::size_t>(pick(rng))];
    for (int s = 0; s < 4; ++s) {
      p[0] += static_cast<float>(step);
      points.push_back(p);
    }
  }
  Mesh m;
  points.push_back({-1, -1, -1});  // fix the bounding box
  points.push_back({1, 1, 1});
  m.vertices = points;
  std::uniform_int_distribution<int> any(0, static_cast<int>(points.size()) - 1);
  for (int t = 0; t < 30000; ++t) {  // 90 000 corners: several parallel bands and buckets
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    for (int k = 0; k < 3; ++k) m.vertices.push_back(points[static_cast<std::size_t>(any(rng))]);
    m.triangles.push_back({base, base + 1, base + 2});
  }
  const MeshCleanOptions options{.weld_tolerance = 1e-3, .area_tolerance = 0};
  const Mesh expected = brute_force_clean(m, 1e-3 * bounding_box(m).diagonal());
  for (int threads : {1, 2, 3, 8}) {
    const ThreadExecutor executor(threads);
    const ExecutorScope scope(executor);
    auto c = clean_mesh(m, "soup", options);
    ASSERT_TRUE(c.has_value()) << c.error().to_string();
    EXPECT_EQ(c->mesh.vertices, expected.vertices) << threads << " threads";
    EXPECT_EQ(c->mesh.triangles, expected.triangles) << threads << " threads";
  }
}

TEST(MeshClean, CountsBoundaryLoopsAndNonManifoldEdges) {
  Mesh open = test::box({0, 0, 0}, {1, 1, 1});
  open.triangles.erase(open.triangles.begin(), open.triangles.begin() + 2);  // remove the bottom
  auto c = clean_mesh(open, "open box");
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->report.boundary_edges, 4u);
  EXPECT_EQ(c->report.boundary_loops, 1u);
  EXPECT_EQ(c->report.non_manifold_edges, 0u);

  Mesh fin;  // three triangles on one edge (a fin), plus a separate triangle
  fin.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0},
                  {0, 0, 1}, {5, 5, 5}, {6, 5, 5}, {5, 6, 5}};
  fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {5, 6, 7}};
  auto f = clean_mesh(fin, "fin");
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->report.non_manifold_edges, 1u);
  EXPECT_EQ(f->report.boundary_edges, 6u + 3u);
  EXPECT_EQ(f->report.boundary_loops, 2u);
}

TEST(MeshClean, DropsZeroAreaTrianglesAndRefusesDegenerateOnlyMeshes) {
  Mesh m = test::box({0, 0, 0}, {1, 1, 1});
  m.vertices.push_back({0.5f, 0, 0});
  m.triangles.push_back({0, 1, 8});  // collinear
  m.triangles.push_back({2, 2, 3});  // repeated corner
  auto c = clean_mesh(m, "box");
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->report.dropped_triangles, 2u);
  EXPECT_EQ(c->report.triangles, 12u);
  EXPECT_EQ(c->report.unused_vertices, 1u);

  Mesh flat;
  flat.vertices = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  flat.triangles = {{0, 1, 2}, {1, 2, 3}, {0, 0, 1}};
  auto d = clean_mesh(flat, "flat.stl");
  ASSERT_FALSE(d.has_value());
  EXPECT_EQ(d.error().file, "flat.stl");
  EXPECT_NE(d.error().message.find("zero area"), std::string::npos);
  EXPECT_NE(d.error().message.find("no triangles"), std::string::npos);
  EXPECT_FALSE(clean_mesh(Mesh{}, "e").has_value());
  EXPECT_EQ(clean_mesh(flat, "x", {.weld_tolerance = -1}).error().field, "weld_tolerance");
}

TEST(MeshSmooth, ShrinksASphereUniformlyAndConverges) {
  const Mesh ico = test::icosphere(4);
  MeshSmoothStats stats;
  auto s = smooth_mesh(ico, {}, &stats);
  ASSERT_TRUE(s.has_value());
  double lo = 1e9, hi = 0;
  for (const Vec3f& v : *s) {
    const double r = std::sqrt(double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2]);
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  EXPECT_LT(hi, 1.0);  // mean-curvature flow shrinks a sphere
  EXPECT_GT(lo, 0.9);
  EXPECT_LT(hi - lo, 0.01 * (1 - lo) + 1e-4);  // and keeps it round
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(stats.iterations[k], 0);
    EXPECT_LE(stats.residual[k], 1e-3);
  }
}

TEST(MeshSmooth, RemovesBumpsAndWorksOnOpenAndNonManifoldMeshes) {
  const Mesh bumpy = test::bumpy_sphere(96, 48, 0.02, 12);
  auto s = smooth_mesh(bumpy, {.s = 30});
  ASSERT_TRUE(s.has_value());
  auto spread = [](const std::vector<Vec3f>& v) {
    double lo = 1e9, hi = 0;
    for (std::size_t i = 1; i + 1 < v.size(); ++i) {
      const double r = std::sqrt(double(v[i][0]) * v[i][0] + double(v[i][1]) * v[i][1] +
                                 double(v[i][2]) * v[i][2]);
      lo = std::min(lo, r), hi = std::max(hi, r);
    }
    return hi - lo;
  };
  EXPECT_LT(spread(*s), 0.5 * spread(bumpy.vertices));

  Mesh open = test::icosphere(3);
  std::erase_if(open.triangles, [&](const Triangle& t) { return open.vertices[t[0]][2] > 0.5f; });
  open.triangles.push_back({0, 5, 11});  // re-add one cap triangle as a stray
  auto o = smooth_mesh(open, {});
  ASSERT_TRUE(o.has_value());
  for (const Vec3f& v : *o)
    for (float x : v) EXPECT_TRUE(std::isfinite(x));
  EXPECT_EQ(smooth_mesh(open, {.s = 0}).error().field, "s");
  EXPECT_EQ(smooth_mesh(open, {.tolerance = 1}).error().field, "tolerance");
}

TEST(ZBuffer, ViewFramesAreOrthonormalAndParse) {
  for (const char* text : {"+z", "-z", "x", "-x", "+y", "-y", "30,45", "-120,-10", "0,90"}) {
    auto d = parse_view_direction(text);
    ASSERT_TRUE(d.has_value()) << text;
    auto f = make_view_frame(*d);
    ASSERT_TRUE(f.has_value()) << text;
    const Vec3d c{f->right[1] * f->up[2] - f->right[2] * f->up[1],
                  f->right[2] * f->up[0] - f->right[0] * f->up[2],
                  f->right[0] * f->up[1] - f->right[1] * f->up[0]};
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], f->toward[k], 1e-12) << text;
  }
  auto plus_z = make_view_frame({0, 0, 1});
  EXPECT_EQ(plus_z->right, (Vec3d{1, 0, 0}));
  EXPECT_EQ(plus_z->up, (Vec3d{0, 1, 0}));
  EXPECT_FALSE(parse_view_direction("+w").has_value());
  EXPECT_FALSE(parse_view_direction("10,95").has_value());
  EXPECT_FALSE(parse_view_direction("nan,3").has_value());
  EXPECT_EQ(make_view_frame({0, 0, 0}).error().field, "view");
  EXPECT_EQ(make_view_frame({0, 0, 1}, Vec3d{0, 0, 2}).error().field, "up");
}

TEST(ZBuffer, SphereHeightsMatchTheAnalyticSurface) {
  const Mesh ico = test::icosphere(5, 2.0);  // 20 480 triangles; chord error ≈ R(1 − cos(e/2))
  auto frame = make_view_frame({0, 0, 1});
  const DepthGrid grid{.rows = 161, .cols = 161, .pitch = 0.025, .origin_u = -2, .origin_v = -2};
  const DepthBuffer d = render_depth(ico.vertices, ico.triangles, *frame, grid, 2);
  std::size_t inside = 0;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      const double u = -2 + c * 0.025, v = -2 + r * 0.025, rho2 = u * u + v * v;
      const std::size_t i = static_cast<std::size_t>(r) * grid.cols + c;
      if (rho2 < 1.9 * 1.9) {
        ASSERT_GE(d.triangle[i], 0);
        EXPECT_NEAR(d.height[i], std::sqrt(4 - rho2), 0.004) << u << "," << v;
        EXPECT_LE(d.height[i], std::sqrt(4 - rho2) + 1e-5);  // inscribed facets never stick out
        ++inside;
      }
      if (rho2 > 2.0 * 2.0) {
        EXPECT_EQ(d.triangle[i], -1);
      }
    }
  EXPECT_GT(inside, 10000u);
}

TEST(ZBuffer, TorusHeightsMatchTheAnalyticSurface) {
  const Mesh t = test::torus(3, 1, 256, 96);
  auto frame = make_view_frame({0, 0, 1});
  const DepthGrid grid{.rows = 201, .cols = 201, .pitch = 0.04, .origin_u = -4, .origin_v = -4};
  const DepthBuffer d = render_depth(t.vertices, t.triangles, *frame, grid, 1);
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      const double u = -4 + c * 0.04, v = -4 + r * 0.04, rho = std::sqrt(u * u + v * v);
      const std::size_t i = static_cast<std::size_t>(r) * grid.cols + c;
      if (std::abs(rho - 3) < 0.9) {
        EXPECT_NEAR(d.height[i], std::sqrt(1 - (rho - 3) * (rho - 3)), 0.01) << r << "," << c;
      }
      if (std::abs(rho - 3) > 1.01) {
        EXPECT_EQ(d.triangle[i], -1) << "the hole and the outside are background";
      }
    }
}

TEST(ZBuffer, BoxTopIsExactAtEverySampleCentreIncludingItsEdges) {
  const Mesh b = test::box({0, 0, -1}, {1, 2, 0.75f});
  auto frame = make_view_frame({0, 0, 1});
  const DepthGrid grid{.rows = 21, .cols = 11, .pitch = 0.1, .origin_u = 0, .origin_v = 0};
  const DepthBuffer d = render_depth(b.vertices, b.triangles, *frame, grid);
  EXPECT_EQ(d.covered(), 21u * 11u);
  for (float h : d.height) EXPECT_EQ(h, 0.75f);
}

TEST(ZBuffer, MatchesABruteForceOracleOnARandomSoup) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> pos(0, 10);
  Mesh m;
  for (int t = 0; t < 300; ++t) {
    for (int k = 0; k < 3; ++k) m.vertices.push_back({pos(rng), pos(rng), pos(rng)});
    m.triangles.push_back({3u * t, 3u * t + 1, 3u * t + 2});
  }
  auto frame = make_view_frame({0, 0, 1});
  const DepthGrid grid{.rows = 57, .cols = 63, .pitch = 0.17, .origin_u = 0.3, .origin_v = 0.1};
  const DepthBuffer d = render_depth(m.vertices, m.triangles, *frame, grid, 2);
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c) {
      const double u = 0.3 + c * 0.17, v = 0.1 + r * 0.17;
      double best = -1e300;
      for (const Triangle& t : m.triangles) {  // barycentric coordinates, in double
        const Vec3f &a = m.vertices[t[0]], &b = m.vertices[t[1]], &cc = m.vertices[t[2]];
        const double den = (double(b[1]) - cc[1]) * (double(a[0]) - cc[0]) +
                           (double(cc[0]) - b[0]) * (double(a[1]) - cc[1]);
        if (den == 0) continue;
        const double l0 =
            ((double(b[1]) - cc[1]) * (u - cc[0]) + (double(cc[0]) - b[0]) * (v - cc[1])) / den;
        const double l1 =
            ((double(cc[1]) - a[1]) * (u - cc[0]) + (double(a[0]) - cc[0]) * (v - cc[1])) / den;
        const double l2 = 1 - l0 - l1;
        if (l0 < -1e-9 || l1 < -1e-9 || l2 < -1e-9) continue;
        best = std::max(best, l0 * a[2] + l1 * b[2] + l2 * cc[2]);
      }
      const std::size_t i = static_cast<std::size_t>(r) * grid.cols + c;
      if (best < -1e299) {
        EXPECT_EQ(d.triangle[i], -1);
      } else {
        ASSERT_GE(d.triangle[i], 0) << r << "," << c;
        EXPECT_NEAR(d.height[i], best, 1e-4);
      }
    }
}

}  // namespace
}  // namespace basso
