// Implicit cotangent-Laplacian smoothing (mesh_smooth.h): assembly of A = M + t·L_c straight into
// compressed row storage (rows are vertices; per-row sort and merge of the triangle
// contributions), then one block-IC(0)-preconditioned CG solve for x, y and z together
// (sparse_pcg.h).
#include "basso/core/mesh_smooth.h"

#include <algorithm>
#include <cmath>

#include "parallel_rows.h"
#include "sparse_pcg.h"

namespace basso {
namespace {

constexpr double kMaxCot = 1e4;

struct Entry {  // half of a cotangent weight, ½·cot γ, filed under one end of its edge
  std::uint32_t col;
  float w;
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
detail::CsrMatrix assemble(const Mesh& mesh, double s, std::vector<double>& mass, double& mean_edge,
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
      entries[static_cast<std::size_t>(fill[a]++)] = {b, static_cast<float>(0.5 * cot)};
      entries[static_cast<std::size_t>(fill[b]++)] = {a, static_cast<float>(0.5 * cot)};
    }
  }
  detail::CsrMatrix A;
  A.n = static_cast<int>(n);
  A.start.resize(n + 1);
  A.col.resize(entries.size() + n);
  A.value.resize(entries.size() + n);
  std::size_t nz = 0;
  for (std::size_t i = 0; i < n; ++i) {
    A.start[i] = static_cast<int>(nz);
    Entry* first = entries.data() + start[i];
    Entry* last = entries.data() + start[i + 1];
    std::sort(first, last, [](const Entry& x, const Entry& y) { return x.col < y.col; });
    double diagonal = mass[i];
    std::size_t diagonal_at = 0;
    bool diagonal_written = false;
    for (Entry* q = first; q != last;) {
      double w = 0;
      const std::uint32_t col = q->col;
      for (; q != last && q->col == col; ++q) w += q->w;
      diagonal += t * w;
      if (!diagonal_written && col > i) {
        A.col[nz] = static_cast<std::uint32_t>(i);
        diagonal_at = nz++;
        diagonal_written = true;
      }
      A.col[nz] = col;
      A.value[nz++] = -t * w;
    }
    if (!diagonal_written) {
      A.col[nz] = static_cast<std::uint32_t>(i);
      diagonal_at = nz++;
    }
    A.value[diagonal_at] = diagonal;
  }
  A.start[n] = static_cast<int>(nz);
  A.col.resize(nz);
  A.value.resize(nz);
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
  const detail::CsrMatrix A = assemble(mesh, options.s, mass, local.mean_edge, local.t);
  const Box3 box = bounding_box(mesh);
  const std::size_t n = mesh.vertices.size();
  // Warm start at X, written as a solve for the detail layer D = X − X_s from 0:
  // A D = A X − M X = t·L_c X, so the stopping rule measures D's own accuracy (not that of X_s,
  // whose norm is the whole model's). X is centred on the bounding box first.
  std::vector<double> x(3 * n), rhs(3 * n), detail(3 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      x[3 * i + std::size_t(k)] =
          double(mesh.vertices[i][k]) - 0.5 * (double(box.min[k]) + box.max[k]);
  const int blocks = detail::pcg_blocks(A.n);
  const int workers = detail::worker_count(options.threads, blocks, A.value.size());
  detail::parallel_rows(A.n, workers, [&](int begin, int end, int) {
    for (auto i = static_cast<std::size_t>(begin); i < static_cast<std::size_t>(end); ++i) {
      double lx[3] = {0, 0, 0};
      for (int q = A.start[i]; q < A.start[i + 1]; ++q) {
        const std::size_t j = 3 * std::size_t{A.col[static_cast<std::size_t>(q)]};
        const double v = A.value[static_cast<std::size_t>(q)];
        for (int k = 0; k < 3; ++k) lx[k] += v * x[j + std::size_t(k)];
      }
      for (int k = 0; k < 3; ++k)
        rhs[3 * i + std::size_t(k)] = lx[k] - mass[i] * x[3 * i + std::size_t(k)];
    }
  });
  const detail::IncompleteCholesky ic = detail::incomplete_cholesky(A, blocks, workers);
  const detail::Pcg3Stats solved =
      detail::solve_pcg3(A, ic, rhs, detail, options.tolerance, options.max_iterations, workers);
  local.iterations = solved.iterations;
  local.residual = solved.residual;
  if (options.cancel.cancelled()) return fail(ErrorCode::cancelled, "cancelled while smoothing");
  std::vector<Vec3f> out(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      out[i][k] = static_cast<float>(x[3 * i + std::size_t(k)] - detail[3 * i + std::size_t(k)] +
                                     0.5 * (double(box.min[k]) + box.max[k]));
  if (stats) *stats = local;
  return out;
}

}  // namespace basso
