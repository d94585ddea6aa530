#pragma once
// Implicit cotangent-Laplacian smoothing of a mesh (Desbrun, Meyer, Schröder and Barr 1999), the
// M_smooth of Wang 2011, §4.2: one backward-Euler step of the heat flow,
//     (I + t·L) X_s = X,   L = M⁻¹ L_c,   t = s · ē²,
// solved in the symmetric form (M + t·L_c) X_s = M X by conjugate gradients (Eigen, Jacobi
// preconditioner) warm-started at X (as a solve for X − X_s from 0, see tolerance). L_c is the
// cotangent Laplacian with weights w_ij = ½ Σ max(cot γ, 0) over the triangles sharing edge ij (γ
// the angle opposite the edge; clamped at 0 so obtuse triangles never give negative weights, and at
// 1e4 for needle triangles); M is the lumped (barycentric) mass, a third of each incident
// triangle's area; ē is the mean edge length, so s is the smoothing scale in edges (the heat
// kernel's σ is ē·√(2s)). Everything is assembled per triangle (vertex–face adjacency), so open
// boundaries and non-manifold vertices need no special case. docs/relief.md, "Reliefs from 3D
// models".

#include <array>
#include <vector>

#include "basso/base/cancel.h"
#include "basso/base/error.h"
#include "basso/core/mesh.h"

namespace basso {

struct MeshSmoothOptions {
  // Smoothing time in units of the squared mean edge length: t = s·ē². Larger s removes coarser
  // detail. Unitless, default 8, range (0, 10000].
  double s = 8.0;
  // Conjugate-gradient stopping rule, relative to the detail layer: the solve is for
  // D = X − X_s (A D = t·L_c X, from D = 0, which is the warm start at X), stopped at
  // ‖r‖ / ‖t·L_c X‖ <= tolerance. Default 1e-3 (D to about 0.1 % of itself), range [1e-12, 0.1].
  double tolerance = 1e-3;
  // Conjugate-gradient iteration cap per coordinate. Default 500, range [1, 100000].
  int max_iterations = 500;
  // Worker threads (one per coordinate, at most 3); 0 = hardware threads. Range [0, 256].
  int threads = 0;
  // Polled before and after the solve: cancelled → ErrorCode::cancelled.
  CancelToken cancel;
};

struct MeshSmoothStats {
  double mean_edge = 0;              // ē, model units
  double t = 0;                      // s · ē²
  std::array<int, 3> iterations{};   // CG iterations for x, y, z
  std::array<double, 3> residual{};  // final relative residual for x, y, z
};

// X_s for the vertices of `mesh` (same order). Errors: invalid_argument for options out of range
// (field named) or a mesh with an index out of range; cancelled.
Result<std::vector<Vec3f>> smooth_mesh(const Mesh& mesh, const MeshSmoothOptions& options,
                                       MeshSmoothStats* stats = nullptr);

}  // namespace basso
