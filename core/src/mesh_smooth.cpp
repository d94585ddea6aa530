// Implicit cotangent-Laplacian smoothing (mesh_smooth.h): assembly of A = M + t·L_c straight into
// compressed row storage (rows are vertices; per-row sort and merge of the triangle
// contributions), then one block-IC(0)-preconditioned CG solve for x, y and z together
// (sparse_pcg.h).
#include "basso/core/mesh_smooth.h"

#include <algorithm>
#include <cmath>

#include "basso/base/parallel.h"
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

// One triangle's share: twice its area, its edge lengths and ½·cot of its corner angles (clamped
// to [0, kMaxCot]; 0 on a zero-area triangle).
struct TriangleTerms {
  double twice_area;
  double edge[3];     // |corner k+1 − corner k|
  float half_cot[3];  // at corner k, weight of the edge opposite it
};

TriangleTerms triangle_terms(const Mesh& mesh, const Triangle& tri) {
  auto p = [&](std::uint32_t i, int k) { return double(mesh.vertices[i][k]); };
  TriangleTerms out;
  for (int k = 0; k < 3; ++k) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a)
      d2 += (p(tri[k], a) - p(tri[(k + 1) % 3], a)) * (p(tri[k], a) - p(tri[(k + 1) % 3], a));
    out.edge[k] = std::sqrt(d2);
  }
  double e[3][3];  // e[k] = corner k+2 - corner k+1 (the edge opposite corner k)
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a) e[k][a] = p(tri[(k + 2) % 3], a) - p(tri[(k + 1) % 3], a);
  const double cx = e[0][1] * e[1][2] - e[0][2] * e[1][1],
               cy = e[0][2] * e[1][0] - e[0][0] * e[1][2],
               cz = e[0][0] * e[1][1] - e[0][1] * e[1][0];
  out.twice_area = std::sqrt(cx * cx + cy * cy + cz * cz);
  for (int k = 0; k < 3; ++k) {
    // Angle at corner k between the edges to corners k+1 and k+2: -e[k+2] and e[k+1].
    const double* u = e[(k + 2) % 3];
    const double* v = e[(k + 1) % 3];
    const double dot = -(u[0] * v[0] + u[1] * v[1] + u[2] * v[2]);
    const double cot = out.twice_area > 0 ? std::clamp(dot / out.twice_area, 0.0, kMaxCot) : 0.0;
    out.half_cot[k] = static_cast<float>(0.5 * cot);
  }
  return out;
}

// A = M + t·L_c and the lumped masses on `threads` workers at most (0 = the executor's);
// `mean_edge` gets ē. Three parallel passes: the triangles'
// terms; then each row of A from its vertex's triangles (in triangle order, so every sum is
// taken in the same order whatever the thread count), sorted and merged in place; then the rows
// packed. The edge lengths are summed serially in triangle order.
detail::CsrMatrix assemble(const Mesh& mesh, double s, int threads, std::vector<double>& mass,
                           double& mean_edge, double& t) {
  const std::size_t n = mesh.vertices.size();
  const int triangles = static_cast<int>(mesh.triangles.size());
  const ParallelOptions rows{.max_workers = threads, .min_items_per_worker = 1 << 14};
  std::vector<TriangleTerms> terms(mesh.triangles.size());
  parallel_for(
      triangles,
      [&](int begin, int end, int) {
        for (int i = begin; i < end; ++i)
          terms[std::size_t(i)] = triangle_terms(mesh, mesh.triangles[std::size_t(i)]);
      },
      rows);
  double edge_sum = 0;
  for (const TriangleTerms& x : terms)
    for (double e : x.edge) edge_sum += e;
  mean_edge = edge_sum / (3.0 * static_cast<double>(mesh.triangles.size()));
  t = s * mean_edge * mean_edge;

  // The triangles at each vertex, in increasing order (a counting sort).
  std::vector<std::uint32_t> first(n + 1, 0);
  for (const Triangle& tri : mesh.triangles)
    for (std::uint32_t i : tri) ++first[i + 1];
  for (std::size_t i = 0; i < n; ++i) first[i + 1] += first[i];
  std::vector<std::uint32_t> around(first[n]);
  {
    std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
    for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f)
      for (std::uint32_t i : mesh.triangles[f]) around[fill[i]++] = f;
  }
  // Row i's capacity: 2 entries per corner at i plus the diagonal, at 2·first[i] + i.
  std::vector<std::uint32_t> col(2 * std::size_t{first[n]} + n);
  std::vector<double> value(col.size());
  std::vector<std::uint32_t> length(n);
  mass.assign(n, 0.0);
  parallel_for(
      static_cast<int>(n),
      [&](int begin, int end, int) {
        std::vector<Entry> entries;
        for (auto i = static_cast<std::uint32_t>(begin); i < static_cast<std::uint32_t>(end); ++i) {
          entries.clear();
          double m = 0;
          for (std::uint32_t q = first[i]; q < first[i + 1]; ++q) {
            if (q > first[i] && around[q] == around[q - 1]) continue;  // a repeated corner
            const Triangle& tri = mesh.triangles[around[q]];
            const TriangleTerms& x = terms[around[q]];
            for (int k = 0; k < 3; ++k) {
              if (tri[k] == i) m += x.twice_area / 6.0;
              const std::uint32_t a = tri[(k + 1) % 3], b = tri[(k + 2) % 3];
              if (a == i) entries.push_back({b, x.half_cot[k]});
              if (b == i) entries.push_back({a, x.half_cot[k]});
            }
          }
          mass[i] = m;
          std::sort(entries.begin(), entries.end(),
                    [](const Entry& x, const Entry& y) { return x.col < y.col; });
          const std::size_t row = 2 * std::size_t{first[i]} + i;
          std::size_t nz = row, diagonal_at = 0;
          double diagonal = m;
          bool diagonal_written = false;
          for (auto q = entries.begin(); q != entries.end();) {
            double w = 0;
            const std::uint32_t c = q->col;
            for (; q != entries.end() && q->col == c; ++q) w += q->w;
            diagonal += t * w;
            if (!diagonal_written && c > i) {
              col[nz] = i;
              diagonal_at = nz++;
              diagonal_written = true;
            }
            col[nz] = c;
            value[nz++] = -t * w;
          }
          if (!diagonal_written) {
            col[nz] = i;
            diagonal_at = nz++;
          }
          value[diagonal_at] = diagonal;
          length[i] = static_cast<std::uint32_t>(nz - row);
        }
      },
      rows);
  detail::CsrMatrix A;
  A.n = static_cast<int>(n);
  A.start.resize(n + 1);
  A.start[0] = 0;
  for (std::size_t i = 0; i < n; ++i) A.start[i + 1] = A.start[i] + static_cast<int>(length[i]);
  A.col.resize(static_cast<std::size_t>(A.start[n]));
  A.value.resize(A.col.size());
  parallel_for(
      static_cast<int>(n),
      [&](int begin, int end, int) {
        for (auto i = static_cast<std::size_t>(begin); i < static_cast<std::size_t>(end); ++i) {
          const std::size_t from = 2 * std::size_t{first[i]} + i;
          const auto to = static_cast<std::size_t>(A.start[i]);
          std::copy_n(col.begin() + std::ptrdiff_t(from), length[i],
                      A.col.begin() + std::ptrdiff_t(to));
          std::copy_n(value.begin() + std::ptrdiff_t(from), length[i],
                      A.value.begin() + std::ptrdiff_t(to));
        }
      },
      rows);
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
  const detail::CsrMatrix A =
      assemble(mesh, options.s, options.threads, mass, local.mean_edge, local.t);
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
