// CGAL as the oracle of basso's mesh features (mesh_features.h), in this test only: CGAL stays out
// of the product's curvature and crease code (its headers cost ~1 GB and a minute per translation
// unit), and this file proves the two agree.
//  - Curvatures: CGAL::Monge_via_jet_fitting (Cazals & Pouget 2005; a degree-4 jet fitted by least
//    squares to the vertex's 3-ring, Monge form of degree 2) against basso's Rusinkiewicz 2004
//    tensors, on a sphere of random radius, a random torus and a random Gaussian bump, each
//    randomly rotated; both against the analytic curvatures where they are known.
//  - Creases: CGAL::Polygon_mesh_processing::detect_sharp_edges at the same angle against
//    crease_edges, edge for edge, on a box and on randomly perturbed polyhedra, open and closed.
// Kernel: Simple_cartesian<double>; neither algorithm needs exact predicates.
#define CGAL_EIGEN3_ENABLED 1
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "basso/core/mesh_features.h"
#include "support/mesh_fixtures.h"

namespace basso {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using JetFitting = CGAL::Monge_via_jet_fitting<Kernel>;

// Vertex neighbours (one ring) of every vertex.
std::vector<std::set<std::uint32_t>> one_rings(const Mesh& m) {
  std::vector<std::set<std::uint32_t>> ring(m.vertices.size());
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      ring[t[k]].insert(t[(k + 1) % 3]);
      ring[t[k]].insert(t[(k + 2) % 3]);
    }
  return ring;
}

// The vertices within `rings` edges of v, v first: CGAL's jet is centred on the first point.
std::vector<std::uint32_t> k_ring(const std::vector<std::set<std::uint32_t>>& ring, std::uint32_t v,
                                  int rings) {
  std::set<std::uint32_t> seen{v};
  std::vector<std::uint32_t> front{v};
  for (int k = 0; k < rings; ++k) {
    std::vector<std::uint32_t> next;
    for (std::uint32_t u : front)
      for (std::uint32_t w : ring[u])
        if (seen.insert(w).second) next.push_back(w);
    front = std::move(next);
  }
  std::vector<std::uint32_t> out{v};
  for (std::uint32_t u : seen)
    if (u != v) out.push_back(u);
  return out;
}

struct Principal {
  double k1, k2;  // k1 >= k2, basso's sign convention (sphere, outward normal: +1/R)
};

// CGAL's jet fit at vertex v, its normal oriented along basso's. CGAL's Monge form writes the
// surface as z = ½(k1 x² + k2 y²) + ... along its normal, so a sphere seen with the outward normal
// has k = −1/R: basso's (k1, k2) = (−k2, −k1) of CGAL's.
Principal jet_fit(const Mesh& m, const std::vector<std::uint32_t>& around, const Vec3d& normal) {
  std::vector<Point> pts;
  for (std::uint32_t u : around)
    pts.emplace_back(m.vertices[u][0], m.vertices[u][1], m.vertices[u][2]);
  JetFitting fit;
  JetFitting::Monge_form monge = fit(pts.begin(), pts.end(), 4, 2);
  monge.comply_wrt_given_normal(Kernel::Vector_3(normal[0], normal[1], normal[2]));
  return {-monge.principal_curvatures(1), -monge.principal_curvatures(0)};
}

// Random rotation of a mesh (uniform axis, uniform angle).
Mesh rotated(Mesh m, std::mt19937& rng) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> a(0, 2 * std::numbers::pi);
  Eigen::Vector3d axis(g(rng), g(rng), g(rng));
  const Eigen::Matrix3d r = Eigen::AngleAxisd(a(rng), axis.normalized()).toRotationMatrix();
  for (Vec3f& p : m.vertices) {
    const Eigen::Vector3d q = r * Eigen::Vector3d(p[0], p[1], p[2]);
    p = {static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2])};
  }
  return m;
}

// A Gaussian bump z = h·exp(−(x² + y²)/(2σ²)) on the square [−1, 1]², n × n vertices.
Mesh gaussian_bump(int n, double h, double sigma) {
  Mesh m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = -1 + 2.0 * i / (n - 1), y = -1 + 2.0 * j / (n - 1);
      m.vertices.push_back(
          {static_cast<float>(x), static_cast<float>(y),
           static_cast<float>(h * std::exp(-(x * x + y * y) / (2 * sigma * sigma)))});
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const auto v = static_cast<std::uint32_t>(j * n + i), nn = static_cast<std::uint32_t>(n);
      m.triangles.push_back({v, v + 1, v + nn + 1});
      m.triangles.push_back({v, v + nn + 1, v + nn});
    }
  return m;
}

struct Agreement {
  double median = 0, p95 = 0;  // of max_i |k_i(basso) − k_i(CGAL)| / scale over the vertices
};

// The agreement over the vertices with use[v] (on the bump: those whose 3-ring has no border).
Agreement compare_with_jets(const Mesh& m, double scale, const std::vector<bool>& use) {
  const auto ring = one_rings(m);
  const std::vector<VertexCurvature> ours = vertex_curvatures(m);
  std::vector<double> err;
  for (std::uint32_t v = 0; v < m.vertices.size(); ++v) {
    if (!use[v] || v % 3 != 0) continue;  // a third of the vertices: the fits dominate the time
    const Principal jet = jet_fit(m, k_ring(ring, v, 3), ours[v].normal);
    err.push_back(std::max(std::abs(ours[v].k1 - jet.k1), std::abs(ours[v].k2 - jet.k2)) / scale);
  }
  std::sort(err.begin(), err.end());
  EXPECT_GT(err.size(), 100u);
  return {err[err.size() / 2], err[err.size() * 95 / 100]};
}

// Tolerances, relative to the model's largest curvature: the two estimators agree to a median of
// 0.02–0.14 % and a 95th percentile of 0.03–0.17 % on these meshes (measured); both converge with
// the edge length h on smooth surfaces (the degree-4 jet as h⁴, Cazals & Pouget 2005; basso's is
// within 0.05 % median of the analytic curvatures of the 160 × 48 torus), so what remains is
// discretisation error. 0.5 % / 1 % leave a 3–6× margin for the random radii, rotations
// and float vertices, and still fail a wrong sign convention, swapped principal directions, or a
// jet not centred on its vertex (7 % median here: the bug this test caught in its own first draft).
constexpr double kMedian = 0.005, kP95 = 0.01;

TEST(MeshFeaturesCgal, CurvaturesMatchJetFittingOnASphereOfRandomRadius) {
  std::mt19937 rng(1504);
  std::uniform_real_distribution<double> radius(0.05, 50);
  for (int trial = 0; trial < 3; ++trial) {
    const double r = radius(rng);
    const Mesh m = rotated(test::icosphere(4, r), rng);
    const Agreement a = compare_with_jets(m, 1 / r, std::vector<bool>(m.vertices.size(), true));
    std::printf("sphere R %.3g: median %.4f, p95 %.4f\n", r, a.median, a.p95);
    EXPECT_LE(a.median, kMedian) << "R " << r;
    EXPECT_LE(a.p95, kP95) << "R " << r;
    for (const VertexCurvature& c : vertex_curvatures(m)) {  // and the truth: k1 = k2 = 1/R
      EXPECT_NEAR(c.k1 * r, 1.0, 0.02);
      EXPECT_NEAR(c.k2 * r, 1.0, 0.02);
    }
  }
}

TEST(MeshFeaturesCgal, CurvaturesMatchJetFittingOnARandomTorus) {
  std::mt19937 rng(1505);
  std::uniform_real_distribution<double> major(1.5, 4), minor(0.3, 1.0);
  for (int trial = 0; trial < 2; ++trial) {
    const double R = major(rng), r = minor(rng);
    const Mesh m = rotated(test::torus(R, r, 160, 48), rng);
    const Agreement a = compare_with_jets(m, 1 / r, std::vector<bool>(m.vertices.size(), true));
    std::printf("torus R %.3g r %.3g: median %.4f, p95 %.4f\n", R, r, a.median, a.p95);
    EXPECT_LE(a.median, kMedian);
    EXPECT_LE(a.p95, kP95);
  }
}

TEST(MeshFeaturesCgal, CurvaturesMatchJetFittingOnARandomGaussianBump) {
  std::mt19937 rng(1506);
  std::uniform_real_distribution<double> height(0.1, 0.5), sigma(0.2, 0.4);
  const int n = 121;
  for (int trial = 0; trial < 2; ++trial) {
    const double h = height(rng), s = sigma(rng);
    const Mesh m = rotated(gaussian_bump(n, h, s), rng);
    std::vector<bool> use(m.vertices.size());
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) use[j * n + i] = std::min({i, j, n - 1 - i, n - 1 - j}) >= 4;
    const Agreement a = compare_with_jets(m, h / (s * s), use);  // |κ| <= h/σ² at the top
    std::printf("bump h %.3g s %.3g: median %.4f, p95 %.4f\n", h, s, a.median, a.p95);
    EXPECT_LE(a.median, kMedian);
    EXPECT_LE(a.p95, kP95);
  }
}

SurfaceMesh surface_mesh(const Mesh& m) {
  SurfaceMesh sm;
  for (const Vec3f& p : m.vertices) sm.add_vertex(Point(p[0], p[1], p[2]));
  for (const Triangle& t : m.triangles) {
    const auto f = sm.add_face(SurfaceMesh::Vertex_index(t[0]), SurfaceMesh::Vertex_index(t[1]),
                               SurfaceMesh::Vertex_index(t[2]));
    EXPECT_NE(f, SurfaceMesh::null_face()) << "not a manifold mesh";
  }
  return sm;
}

// CGAL's sharp edges at `angle_deg`, border edges left out (basso draws those as boundaries).
std::vector<std::array<std::uint32_t, 2>> cgal_sharp(const Mesh& m, double angle_deg) {
  SurfaceMesh sm = surface_mesh(m);
  auto is_sharp = sm.add_property_map<SurfaceMesh::Edge_index, bool>("e:sharp", false).first;
  CGAL::Polygon_mesh_processing::detect_sharp_edges(sm, angle_deg, is_sharp);
  std::vector<std::array<std::uint32_t, 2>> out;
  for (SurfaceMesh::Edge_index e : sm.edges()) {
    if (!is_sharp[e] || sm.is_border(e)) continue;
    const auto a = static_cast<std::uint32_t>(sm.vertex(e, 0)),
               b = static_cast<std::uint32_t>(sm.vertex(e, 1));
    out.push_back({std::min(a, b), std::max(a, b)});
  }
  std::sort(out.begin(), out.end());
  return out;
}

// An icosphere with every vertex moved radially by a random factor: a random convex-ish polyhedron
// with dihedral angles spread over the whole range.
Mesh perturbed_polyhedron(int levels, double amount, std::mt19937& rng) {
  Mesh m = test::icosphere(levels);
  std::uniform_real_distribution<double> f(1 - amount, 1 + amount);
  for (Vec3f& p : m.vertices) {
    const double s = f(rng);
    p = {static_cast<float>(p[0] * s), static_cast<float>(p[1] * s), static_cast<float>(p[2] * s)};
  }
  return m;
}

TEST(MeshFeaturesCgal, CreasesAreCgalsSharpEdgesOnABoxAndRandomPolyhedra) {
  const Mesh box = test::box({0, 0, 0}, {2, 1, 3});
  for (double angle : {30.0, 60.0, 89.0}) {
    EXPECT_EQ(crease_edges(box, angle).size(), 12u) << "the 12 box edges, not the diagonals";
    EXPECT_EQ(crease_edges(box, angle), cgal_sharp(box, angle)) << angle;
  }
  EXPECT_TRUE(crease_edges(box, 91.0).empty());
  EXPECT_EQ(crease_edges(box, 91.0), cgal_sharp(box, 91.0));
  std::mt19937 rng(1507);
  std::uniform_real_distribution<double> angle(2, 178), amount(0.05, 0.6);
  std::size_t compared = 0, sharp = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Mesh m = perturbed_polyhedron(1 + trial % 3, amount(rng), rng);
    if (trial % 4 == 3)  // open: cut off the cap z > 0.6, a border loop
      std::erase_if(m.triangles, [&](const Triangle& t) {
        return m.vertices[t[0]][2] + m.vertices[t[1]][2] + m.vertices[t[2]][2] > 1.8f;
      });
    const double a = angle(rng);
    const auto ours = crease_edges(m, a);
    EXPECT_EQ(ours, cgal_sharp(m, a)) << "trial " << trial << ", angle " << a;
    compared += m.triangles.size() * 3 / 2;
    sharp += ours.size();
  }
  EXPECT_GT(sharp, compared / 10) << "the random cases must exercise both answers";
  EXPECT_LT(sharp, compared * 9 / 10);
}

}  // namespace
}  // namespace basso
