// Suggestive contours (DeCarlo, Finkelstein, Rusinkiewicz & Santella 2003) with per-vertex
// curvature tensors estimated as in Rusinkiewicz 2004, "Estimating curvatures and their
// derivatives on triangle meshes" (§3: per-face second fundamental form from the normals'
// differences along the edges, least squares; §4: re-expressed in each vertex's tangent frame and
// averaged with the Voronoi areas of Meyer et al. 2003). Written from the papers.
#include <algorithm>
#include <array>

#include <Eigen/Dense>

#include "basso/core/mesh_features.h"
#include "mesh_lines_geometry.h"

namespace basso::mesh_lines {
namespace {

// A symmetric 3×3 tensor acting on the tangent plane: xx, yy, zz, xy, xz, yz.
using Sym3 = std::array<double, 6>;

double quadratic(const Sym3& t, const Vec3d& w) {
  return t[0] * w[0] * w[0] + t[1] * w[1] * w[1] + t[2] * w[2] * w[2] +
         2 * (t[3] * w[0] * w[1] + t[4] * w[0] * w[2] + t[5] * w[1] * w[2]);
}

// Vertex normals with Max's (1999) weights: Σ (e₁ × e₂) / (|e₁|² |e₂|²) over the corners.
std::vector<Vec3d> vertex_normals(const Mesh& mesh) {
  std::vector<Vec3d> n(mesh.vertices.size(), Vec3d{0, 0, 0});
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const Vec3d p = to_d(mesh.vertices[t[k]]);
      const Vec3d e1 = sub(to_d(mesh.vertices[t[(k + 1) % 3]]), p);
      const Vec3d e2 = sub(to_d(mesh.vertices[t[(k + 2) % 3]]), p);
      const double w = dot(e1, e1) * dot(e2, e2);
      if (w > 0) n[t[k]] = add(n[t[k]], scale(cross(e1, e2), 1 / w));
    }
  for (Vec3d& v : n) v = normalized(v);
  return n;
}

// Mixed Voronoi areas of a triangle's corners (Meyer, Desbrun, Schröder & Barr 2003, fig. 4).
std::array<double, 3> corner_areas(const std::array<Vec3d, 3>& p) {
  std::array<Vec3d, 3> e;  // e[i] opposite corner i
  for (int i = 0; i < 3; ++i) e[i] = sub(p[(i + 2) % 3], p[(i + 1) % 3]);
  const double area = 0.5 * length(cross(e[0], e[1]));
  std::array<double, 3> l2{dot(e[0], e[0]), dot(e[1], e[1]), dot(e[2], e[2])};
  for (int i = 0; i < 3; ++i)
    if (l2[i] > l2[(i + 1) % 3] + l2[(i + 2) % 3]) {  // obtuse at corner i
      std::array<double, 3> a{area / 4, area / 4, area / 4};
      a[i] = area / 2;
      return a;
    }
  // Barycentric weights of the circumcentre, then each corner's part of the triangle.
  std::array<double, 3> bc;
  for (int i = 0; i < 3; ++i) bc[i] = l2[i] * (l2[(i + 1) % 3] + l2[(i + 2) % 3] - l2[i]);
  const double s = bc[0] + bc[1] + bc[2];
  if (!(s > 0)) return {area / 3, area / 3, area / 3};
  std::array<double, 3> a;
  for (int i = 0; i < 3; ++i) a[i] = 0.5 * area * (bc[(i + 1) % 3] + bc[(i + 2) % 3]) / s;
  return a;
}

// Rodrigues rotation taking unit `from` onto unit `to`, applied to x.
Vec3d rotate(const Vec3d& x, const Vec3d& from, const Vec3d& to) {
  const double c = dot(from, to);
  if (c <= -1 + 1e-12) return scale(x, -1);
  const Vec3d k = cross(from, to);  // |k| = sin
  // R x = x c + (k × x) + k (k·x) / (1 + c)
  return add(add(scale(x, c), cross(k, x)), scale(k, dot(k, x) / (1 + c)));
}

// Per-vertex curvature tensors (second fundamental form in 3D, tangent to the vertex normal).
std::vector<Sym3> curvature_tensors(const Mesh& mesh, const std::vector<Vec3d>& vn) {
  std::vector<Sym3> tensor(mesh.vertices.size(), Sym3{});
  std::vector<double> weight(mesh.vertices.size(), 0.0);
  for (const Triangle& tri : mesh.triangles) {
    const std::array<Vec3d, 3> p{to_d(mesh.vertices[tri[0]]), to_d(mesh.vertices[tri[1]]),
                                 to_d(mesh.vertices[tri[2]])};
    const Vec3d nf = normalized(cross(sub(p[1], p[0]), sub(p[2], p[0])));
    const Vec3d t = normalized(sub(p[1], p[0]));
    if (length(nf) == 0 || length(t) == 0) continue;
    const Vec3d b = cross(nf, t);
    // II [u v]ᵀ = [dn·t dn·b]ᵀ for each edge e (opposite corner i) and dn the normals' change.
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      const Vec3d e = sub(p[k], p[j]), dn = sub(vn[tri[k]], vn[tri[j]]);
      const double u = dot(e, t), v = dot(e, b), du = dot(dn, t), dv = dot(dn, b);
      m(0, 0) += u * u, m(0, 1) += u * v;
      m(1, 1) += u * u + v * v, m(1, 2) += u * v;
      m(2, 2) += v * v;
      rhs(0) += u * du, rhs(1) += v * du + u * dv, rhs(2) += v * dv;
    }
    m(1, 0) = m(0, 1), m(2, 1) = m(1, 2);
    const Eigen::Vector3d efg = m.ldlt().solve(rhs);
    if (!efg.allFinite()) continue;
    const std::array<double, 3> area = corner_areas(p);
    for (int i = 0; i < 3; ++i) {
      const Vec3d tu = rotate(t, nf, vn[tri[i]]), tv = rotate(b, nf, vn[tri[i]]);
      Sym3& s = tensor[tri[i]];
      const double a = area[i];
      auto term = [&](int q, int x, int y) {
        s[q] += a * (efg(0) * tu[x] * tu[y] + efg(1) * (tu[x] * tv[y] + tv[x] * tu[y]) +
                     efg(2) * tv[x] * tv[y]);
      };
      term(0, 0, 0), term(1, 1, 1), term(2, 2, 2), term(3, 0, 1), term(4, 0, 2), term(5, 1, 2);
      weight[tri[i]] += a;
    }
  }
  for (std::size_t v = 0; v < tensor.size(); ++v)
    if (weight[v] > 0)
      for (double& x : tensor[v]) x /= weight[v];
  return tensor;
}

}  // namespace

// κ_r·|w|² = wᵀ II w has the sign of κ_r and the same zero set; at its zeros
// D_w κ_r = D_w(wᵀ II w) / |w|². The zero set is linear per face (values interpolated from the
// vertices), its derivative the face gradient ∇s = Σ s_i (n_f × e_i) / (2A).
std::vector<Line3> suggestive_contours(const Mesh& mesh, const EdgeTable&, const Vec3d& toward,
                                       double threshold) {
  const std::vector<Vec3d> vn = vertex_normals(mesh);
  const std::vector<Sym3> tensor = curvature_tensors(mesh, vn);
  std::vector<double> s(mesh.vertices.size());
  for (std::size_t v = 0; v < s.size(); ++v) {
    const Vec3d w = sub(toward, scale(vn[v], dot(toward, vn[v])));
    s[v] = quadratic(tensor[v], w);
  }
  std::vector<Line3> out;
  for (const Triangle& tri : mesh.triangles) {
    const std::array<double, 3> sv{s[tri[0]], s[tri[1]], s[tri[2]]};
    const bool pos0 = sv[0] >= 0;
    if ((sv[1] >= 0) == pos0 && (sv[2] >= 0) == pos0) continue;
    const std::array<Vec3d, 3> p{to_d(mesh.vertices[tri[0]]), to_d(mesh.vertices[tri[1]]),
                                 to_d(mesh.vertices[tri[2]])};
    const Vec3d c = cross(sub(p[1], p[0]), sub(p[2], p[0]));
    const double area2 = length(c);
    if (!(area2 > 0)) continue;
    const Vec3d nf = scale(c, 1 / area2);
    if (dot(nf, toward) <= 0) continue;  // front faces only
    Vec3d grad{0, 0, 0};
    for (int i = 0; i < 3; ++i)
      grad = add(grad, scale(cross(nf, sub(p[(i + 2) % 3], p[(i + 1) % 3])), sv[i] / area2));
    const Vec3d w = sub(toward, scale(nf, dot(toward, nf)));
    const double w2 = dot(w, w);
    if (!(w2 > 1e-12) || dot(grad, w) / w2 <= threshold) continue;
    Vec3d ends[2];
    int n = 0;
    for (int i = 0; i < 3 && n < 2; ++i) {
      const int j = (i + 1) % 3;
      if ((sv[i] >= 0) == (sv[j] >= 0)) continue;
      const double f = sv[i] / (sv[i] - sv[j]);
      ends[n++] = add(p[i], scale(sub(p[j], p[i]), f));
    }
    if (n == 2) out.push_back({ends[0], ends[1], MeshLineKind::suggestive});
  }
  return out;
}

}  // namespace basso::mesh_lines

namespace basso {

// The tensor restricted to the tangent plane of the vertex normal, in an orthonormal frame (t, b),
// and its eigen-decomposition: the principal curvatures and directions.
std::vector<VertexCurvature> vertex_curvatures(const Mesh& mesh) {
  using namespace mesh_lines;
  const std::vector<Vec3d> vn = vertex_normals(mesh);
  const std::vector<Sym3> tensor = curvature_tensors(mesh, vn);
  std::vector<VertexCurvature> out(vn.size());
  for (std::size_t v = 0; v < vn.size(); ++v) {
    const Vec3d& n = vn[v];
    if (length(n) == 0) continue;
    const Vec3d axis = std::abs(n[0]) < 0.6 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
    const Vec3d t = normalized(cross(axis, n)), b = cross(n, t);
    auto bilinear = [&](const Vec3d& x, const Vec3d& y) {
      const Sym3& s = tensor[v];
      return s[0] * x[0] * y[0] + s[1] * x[1] * y[1] + s[2] * x[2] * y[2] +
             s[3] * (x[0] * y[1] + x[1] * y[0]) + s[4] * (x[0] * y[2] + x[2] * y[0]) +
             s[5] * (x[1] * y[2] + x[2] * y[1]);
    };
    Eigen::Matrix2d m;
    m << bilinear(t, t), bilinear(t, b), bilinear(t, b), bilinear(b, b);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(m);  // ascending eigenvalues
    VertexCurvature& c = out[v];
    c.normal = n;
    c.k1 = eig.eigenvalues()(1), c.k2 = eig.eigenvalues()(0);
    const Eigen::Vector2d e1 = eig.eigenvectors().col(1);
    c.d1 = normalized(add(scale(t, e1(0)), scale(b, e1(1))));
    c.d2 = cross(n, c.d1);
  }
  return out;
}

}  // namespace basso
