// The smoothing solver (block-IC(0) CG on x, y, z at once) against a direct sparse Cholesky
// solve of the same system, assembled here independently from the formula of mesh_smooth.h, on
// random small meshes: closed, open, with needle triangles and stray vertices.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <random>

#include "basso/base/parallel.h"
#include "basso/core/mesh_smooth.h"
#include "support/mesh_fixtures.h"

namespace basso {
namespace {

// X_s = (M + t·L_c)⁻¹ M X by a direct factorisation, t = s·ē², weights ½·clamp(cot γ, 0, 1e4),
// lumped masses area/3.
std::vector<Vec3f> direct_smooth(const Mesh& m, double s) {
  const int n = static_cast<int>(m.vertices.size());
  auto P = [&](std::uint32_t i) {
    return Eigen::Vector3d(m.vertices[i][0], m.vertices[i][1], m.vertices[i][2]);
  };
  double edges = 0;
  for (const Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k) edges += (P(t[k]) - P(t[(k + 1) % 3])).norm();
  const double mean = edges / (3.0 * static_cast<double>(m.triangles.size()));
  const double time = s * mean * mean;
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(n);
  for (const Triangle& t : m.triangles) {
    const double twice_area = (P(t[1]) - P(t[0])).cross(P(t[2]) - P(t[0])).norm();
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t o = t[k], a = t[(k + 1) % 3], b = t[(k + 2) % 3];
      mass[o] += twice_area / 6;
      const double cot =
          twice_area > 0 ? std::clamp((P(a) - P(o)).dot(P(b) - P(o)) / twice_area, 0.0, 1e4) : 0;
      const double w = 0.5 * cot * time;
      const int ia = static_cast<int>(a), ib = static_cast<int>(b);
      entries.insert(entries.end(), {{ia, ib, -w}, {ib, ia, -w}, {ia, ia, w}, {ib, ib, w}});
    }
  }
  for (int i = 0; i < n; ++i) entries.emplace_back(i, i, mass[i] > 0 ? mass[i] : 1.0);
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  EXPECT_EQ(ldlt.info(), Eigen::Success);
  std::vector<Vec3f> out(m.vertices.size());
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i)
      b[i] = (mass[i] > 0 ? mass[i] : 1.0) * m.vertices[std::size_t(i)][k];
    const Eigen::VectorXd x = ldlt.solve(b);
    for (int i = 0; i < n; ++i) out[std::size_t(i)][k] = static_cast<float>(x[i]);
  }
  return out;
}

// A random test mesh: an icosphere, torus or bumpy sphere, jittered, maybe opened, with a
// needle triangle and a vertex no triangle uses.
Mesh random_mesh(std::mt19937& rng) {
  const int kind = std::uniform_int_distribution<int>(0, 2)(rng);
  Mesh m = kind == 0   ? test::icosphere(3)
           : kind == 1 ? test::torus(2, 0.6, 40, 16)
                       : test::bumpy_sphere(48, 24, 0.05, 5);
  std::normal_distribution<float> jitter(0, 0.01f);
  for (Vec3f& v : m.vertices)
    for (float& x : v) x += jitter(rng);
  if (rng() % 2)
    std::erase_if(m.triangles, [&](const Triangle& t) { return m.vertices[t[0]][2] > 0.4f; });
  const auto a = m.triangles[0][0], b = m.triangles[0][1];
  m.vertices.push_back({m.vertices[a][0] * 0.5f + m.vertices[b][0] * 0.5f + 1e-4f,
                        m.vertices[a][1] * 0.5f + m.vertices[b][1] * 0.5f,
                        m.vertices[a][2] * 0.5f + m.vertices[b][2] * 0.5f});
  m.triangles.push_back({a, b, static_cast<std::uint32_t>(m.vertices.size() - 1)});
  m.vertices.push_back({5, 5, 5});  // unused
  return m;
}

double detail_error(const Mesh& m, const std::vector<Vec3f>& got, const std::vector<Vec3f>& want) {
  double err = 0, norm = 0;
  for (std::size_t i = 0; i < got.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      err += std::pow(double(got[i][k]) - want[i][k], 2);
      norm += std::pow(double(m.vertices[i][k]) - want[i][k], 2);
    }
  return std::sqrt(err / norm);
}

TEST(MeshSmooth, MatchesADirectSolveOnRandomMeshes) {
  std::mt19937 rng(14);
  for (int trial = 0; trial < 8; ++trial) {
    const Mesh m = random_mesh(rng);
    const double s = std::uniform_real_distribution<double>(0.5, 40)(rng);
    const std::vector<Vec3f> want = direct_smooth(m, s);
    auto tight = smooth_mesh(m, {.s = s, .tolerance = 1e-9, .max_iterations = 5000});
    ASSERT_TRUE(tight.has_value());
    // Float vectors in the solver: D = X − X_s to ~1e-5 of itself.
    EXPECT_LT(detail_error(m, *tight, want), 2e-4) << "trial " << trial << ", s " << s;
    EXPECT_EQ((*tight).back(), m.vertices.back());  // the unused vertex stays put
    // The defaults (s = 8, stopping at a relative residual of 1e-3): D to a few % of itself (its
    // smoothest part converges last), i.e. X' = X + 0.2·D to about 1 % of the detail. Bound 5 %:
    // the optimised build stops under 3 %, the sanitizer build (other rounding) at 3.6 %.
    auto loose = smooth_mesh(m, {});
    ASSERT_TRUE(loose.has_value());
    EXPECT_LT(detail_error(m, *loose, direct_smooth(m, 8)), 5e-2) << "trial " << trial;
  }
}

TEST(MeshSmooth, SameResultOnOneThreadAndOnMany) {
  // 2·400·169 triangles, ~68 k vertices: two preconditioner blocks.
  const Mesh m = test::bumpy_sphere(400, 170, 0.02, 9);
  Result<std::vector<Vec3f>> one, many;
  {
    const SerialExecutor serial;  // the assembly on one thread too
    const ExecutorScope scope(serial);
    one = smooth_mesh(m, {.threads = 1});
  }
  {
    const ThreadExecutor threads(4);  // the assembly's rows and triangles in 4 bands
    const ExecutorScope scope(threads);
    many = smooth_mesh(m, {.threads = 4});
  }
  ASSERT_TRUE(one.has_value() && many.has_value());
  EXPECT_EQ(*one, *many);
}

}  // namespace
}  // namespace basso
