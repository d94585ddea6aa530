#pragma once
// Bas and high reliefs from a 3D model: the 3D unsharp-masking method of Wang 2011 ("3D digital
// relief generation", PhD thesis, Bournemouth University), chapter 4. docs/relief.md ("Reliefs
// from 3D models") gives the formulas, the defaults and what each option does.
//
//   cleaned mesh X → M_smooth: (I + t·L) X_s = X, t = s·ē² (§4.2, mesh_smooth.h)
//   → 3D unsharp masking X' = X + λ (X − X_s) (§4.2)
//   → heights along the view: orthographic z-buffer of X' at the output pitch (§4.3, zbuffer.h)
//   → non-linear scaling h' = SF·sgn(h)·a^(1−β)·|h|^β of the heights about the middle of their
//     range, normalised by that range (§4.4); β = 1, λ = 0 is plain linear scaling
//   → Heightfield in mm: the foreground's highest point at 0, background at −depth.
// method = gradient instead hands the z-buffer, as a depth map, to the picture pipeline's depth
// mode (make_bas_relief, Weyrich et al. 2007 / Kerber et al. 2009 gradient compression with
// silhouettes removed).

#include <optional>

#include "basso/base/cancel.h"
#include "basso/base/error.h"
#include "basso/core/heightfield.h"
#include "basso/core/mesh.h"
#include "basso/core/mesh_clean.h"
#include "basso/core/zbuffer.h"

namespace basso {

enum class MeshReliefKind {
  bas,   // bas relief: SF 0.02 of the model's depth (or depth_mm)
  high,  // high relief: SF 0.6 of the model's depth
};
enum class MeshReliefMethod {
  unsharp,   // Wang 2011 ch. 4: 3D unsharp masking + non-linear height scaling (default)
  gradient,  // z-buffer as a depth map through make_bas_relief's depth mode
};

struct MeshReliefOptions {
  MeshReliefKind kind = MeshReliefKind::bas;            // see MeshReliefKind; default bas
  MeshReliefMethod method = MeshReliefMethod::unsharp;  // see MeshReliefMethod; default unsharp

  Vec3d view{0, 0, 1};      // from the model toward the viewer; default +z (looking down)
  std::optional<Vec3d> up;  // up in the relief; default +y for views near ±z, else +z

  // Physical size: the projected model is fitted to width_mm (x extent) or, when width_mm is 0,
  // to height_mm (y extent). mm, default 100 wide; range >= 0, exactly one > 0.
  double width_mm = 100.0;
  double height_mm = 0.0;
  double pitch_mm = 0.1;          // wanted sample spacing, mm (adjusted to fit exactly). > 0
  double max_megasamples = 64.0;  // largest grid accepted, millions of samples. > 0

  // Smoothing scale s of t = s·ē² (mesh_smooth.h). Unitless, default 8, range (0, 10000].
  double smoothing = 8.0;
  // Unsharp-mask strength λ of X' = X + λ(X − X_s). Unitless, default 0.2 (thesis; 0.5 and 1.0
  // deform visibly), range [0, 10]. 0 = no sharpening (and no smoothing solve).
  double lambda = 0.2;
  // Compression exponent β of h' = SF·sgn(h)·a^(1−β)·|h|^β. Unitless, default 0.9 (thesis), range
  // (0, 1]; 1 = linear.
  double beta = 0.9;
  // Threshold a of the same formula, as a fraction of the height range: heights closer than a to
  // the middle are boosted, farther ones compressed. Default 0.1 (thesis), range (0, 1].
  double a = 0.1;
  // Scale factor SF: relief depth = SF × the model's depth along the view (after fitting to the
  // size). 0 = the kind's default (bas 0.02, high 0.6). Range [0, 10].
  double sf = 0.0;
  // Bas relief: the relief depth in mm directly (overrides sf). 0 = use sf. Range [0, 10000].
  double depth_mm = 0.0;

  MeshCleanOptions clean;  // welding tolerances (mesh_clean.h)
  int threads = 0;         // worker threads, 0 = all hardware threads; range [0, 256]
  CancelToken cancel;      // polled between steps: cancelled → ErrorCode::cancelled
};

// The options back when every field is in range; else invalid_argument naming the field.
Result<MeshReliefOptions> validate(MeshReliefOptions options);

struct MeshReliefResult {
  Heightfield field;           // z in [−depth, 0] mm; mask = foreground
  double depth_mm = 0;         // the relief's depth
  double model_depth_mm = 0;   // the foreground's height range along the view before scaling, mm
  double mm_per_unit = 0;      // fit scale: mm per model unit
  double sf = 0;               // the scale factor used (depth_mm / model_depth_mm)
  int cg_iterations = 0;       // most CG iterations over x, y, z (0 when λ = 0)
  std::size_t foreground = 0;  // samples that see the model
};

// The relief of a cleaned mesh (clean_mesh). Errors: invalid_argument for options (field
// named); bad_format "the view sees nothing" when no sample is covered (empty mask) or the model
// is flat along the view's plane; too_large for a grid over max_megasamples; cancelled.
Result<MeshReliefResult> make_mesh_relief(const Mesh& mesh, const MeshReliefOptions& options);

}  // namespace basso
