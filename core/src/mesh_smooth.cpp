// Implicit cotangent-Laplacian smoothing (mesh_smooth.h): assembly of A = M + t·L_c straight into
// compressed row storage (rows are vertices; per-row sort and merge of the triangle
// contributions), then one Eigen conjugate-gradient solve per coordinate, on its own thread.
#include "basso/core/mesh_smooth.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <thread>

namespace basso {
namespace {

using SpMat = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
constexpr double kMaxCot = 1e4;

struct Entry {
  std::uint32_t col;
  double w;
};

Error bad(const char* field, std::string message) {
  Error e{ErrorCode::invalid_argument, std::move(message)};
  e.field = field;
  return e;
}

Result<void> check(const MeshSmoothOptions& o) {
  if (!(o.s > 0 && o.s <= 1e4))
    return std::unexpected(bad("s", "smoothing s must be in (0, 10000]"));
  if (!(o.tolerance >= 1e-12 && o.tolerance <= 0.1))
    return std::unexpected(bad("tolerance", "CG tolerance must be in [1e-12, 0.1]"));
  if (o.max_iterations < 1 || o.max_iterations > 100000)
    return std::unexpected(bad("max_iterations", "must be in [1, 100000]"));
  if (o.threads < 0 || o.threads > 256)
    return std::unexpected(bad("threads", "must be in [0, 256]"));
  return {};
}

// A = M + t·L_c and the lumped masses; `mean_edge` gets ē.
SpMat assemble(const Mesh& mesh, double s, std::vector<double>& mass, double& mean_edge,
               double& t) {
  const std::size_t n = mesh.vertices.size();
  auto p = [&](std::uint32_t i, int k) { return double(mesh.vertices[i][k]); };
  double edge_sum = 0;
  for (const Triangle& tri : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      double d2 = 0;
      for (int a = 0; a < 3; ++a)
        d2 += (p(tri[k], a) - p(tri[(k + 1) % 3], a)) * (p(tri[k], a) - p(tri[(k + 1) % 3], a));
      edge_sum += std::sqrt(d2);
    }
  mean_edge = edge_sum / (3.0 * static_cast<double>(mesh.triangles.size()));
  t = s * mean_edge * mean_edge;

  std::vector<int> start(n + 1, 0);
  for (const Triangle& tri : mesh.triangles)
    for (std::uint32_t i : tri) start[i + 1] += 2;
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<Entry> entries(static_cast<std::size_t>(start[n]));
  std::vector<int> fill(start.begin(), start.end() - 1);
  mass.assign(n, 0.0);
  for (const Triangle& tri : mesh.triangles) {
    double e[3][3];  // e[k] = corner k+2 - corner k+1 (the edge opposite corner k)
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) e[k][a] = p(tri[(k + 2) % 3], a) - p(tri[(k + 1) % 3], a);
    const double cx = e[0][1] * e[1][2] - e[0][2] * e[1][1],
                 cy = e[0][2] * e[1][0] - e[0][0] * e[1][2],
                 cz = e[0][0] * e[1][1] - e[0][1] * e[1][0];
    const double twice_area = std::sqrt(cx * cx + cy * cy + cz * cz);
    for (int k = 0; k < 3; ++k) {
      mass[tri[k]] += twice_area / 6.0;
      // Angle at corner k between the edges to corners k+1 and k+2: -e[k+2] and e[k+1].
      const double* u = e[(k + 2) % 3];
      const double* v = e[(k + 1) % 3];
      const double dot = -(u[0] * v[0] + u[1] * v[1] + u[2] * v[2]);
      const double cot = twice_area > 0 ? std::clamp(dot / twice_area, 0.0, kMaxCot) : 0.0;
      const std::uint32_t a = tri[(k + 1) % 3], b = tri[(k + 2) % 3];
      entries[static_cast<std::size_t>(fill[a]++)] = {b, 0.5 * cot};
      entries[static_cast<std::size_t>(fill[b]++)] = {a, 0.5 * cot};
    }
  }
  SpMat A(static_cast<int>(n), static_cast<int>(n));
  A.resizeNonZeros(static_cast<Eigen::Index>(entries.size() + n));
  int* outer = A.outerIndexPtr();
  int* inner = A.innerIndexPtr();
  double* value = A.valuePtr();
  int nz = 0;
  for (std::size_t i = 0; i < n; ++i) {
    outer[i] = nz;
    Entry* first = entries.data() + start[i];
    Entry* last = entries.data() + start[i + 1];
    std::sort(first, last, [](const Entry& x, const Entry& y) { return x.col < y.col; });
    double diagonal = mass[i];
    bool diagonal_written = false;
    for (Entry* q = first; q != last;) {
      double w = 0;
      const std::uint32_t col = q->col;
      for (; q != last && q->col == col; ++q) w += q->w;
      diagonal += t * w;
      if (!diagonal_written && col > i) {
        inner[nz] = static_cast<int>(i);
        value[nz++] = 0;  // patched below
        diagonal_written = true;
      }
      inner[nz] = static_cast<int>(col);
      value[nz++] = -t * w;
    }
    if (!diagonal_written) {
      inner[nz] = static_cast<int>(i);
      value[nz++] = 0;
    }
    for (int q = outer[i]; q < nz; ++q)
      if (inner[q] == static_cast<int>(i)) value[q] = diagonal;
  }
  outer[n] = nz;
  A.resizeNonZeros(nz);
  return A;
}

}  // namespace

Result<std::vector<Vec3f>> smooth_mesh(const Mesh& mesh, const MeshSmoothOptions& options,
                                       MeshSmoothStats* stats) {
  if (auto ok = check(options); !ok) return std::unexpected(ok.error());
  for (const Triangle& tri : mesh.triangles)
    for (std::uint32_t i : tri)
      if (i >= mesh.vertices.size())
        return std::unexpected(bad("triangles", "a vertex index is out of range"));
  if (options.cancel.cancelled()) return fail(ErrorCode::cancelled, "cancelled before smoothing");
  if (mesh.triangles.empty()) return mesh.vertices;
  std::vector<double> mass;
  MeshSmoothStats local;
  const SpMat A = assemble(mesh, options.s, mass, local.mean_edge, local.t);
  const Box3 box = bounding_box(mesh);
  const auto n = static_cast<Eigen::Index>(mesh.vertices.size());
  Eigen::MatrixX3d x(n, 3), b(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      x(i, k) = double(mesh.vertices[static_cast<std::size_t>(i)][k]) -
                0.5 * (double(box.min[k]) + box.max[k]);
      b(i, k) = mass[static_cast<std::size_t>(i)] * x(i, k);
    }
  // Warm start at X, written as a solve for the detail layer D = X − X_s from 0:
  // A D = A X − M X = t·L_c X, so the stopping rule measures D's own accuracy (not that of X_s,
  // whose norm is the whole model's).
  const Eigen::MatrixX3d detail_rhs = A * x - b;
  Eigen::MatrixX3d detail(n, 3);
  auto solve = [&](int k) {
    Eigen::ConjugateGradient<SpMat, Eigen::Lower | Eigen::Upper> cg;
    cg.setTolerance(options.tolerance);
    cg.setMaxIterations(options.max_iterations);
    cg.compute(A);
    detail.col(k) = cg.solve(detail_rhs.col(k));
    local.iterations[static_cast<std::size_t>(k)] = static_cast<int>(cg.iterations());
    local.residual[static_cast<std::size_t>(k)] = cg.error();
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int workers = std::min(3, options.threads > 0 ? options.threads : static_cast<int>(hw));
  {
    std::vector<std::jthread> pool;
    for (int k = 1; k < 3; ++k)
      if (k < workers) pool.emplace_back(solve, k);
    solve(0);
    for (int k = workers; k < 3; ++k) solve(k);
  }
  if (options.cancel.cancelled()) return fail(ErrorCode::cancelled, "cancelled while smoothing");
  std::vector<Vec3f> out(mesh.vertices.size());
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      out[static_cast<std::size_t>(i)][k] =
          static_cast<float>(x(i, k) - detail(i, k) + 0.5 * (double(box.min[k]) + box.max[k]));
  if (stats) *stats = local;
  return out;
}

}  // namespace basso
