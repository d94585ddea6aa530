#pragma once
// Line drawings from a 3D model and a view (Wang 2011, thesis §5.3.1–5.3.2), the mesh counterpart
// of line_drawing.h: the model's feature lines, projected through the same orthographic view as
// the mesh relief (zbuffer.h), with the hidden parts dropped by the z-buffer, rendered into a line
// image L ∈ [0, 1] that feeds the engraved-line and smooth sunken reliefs (sunken_relief.h) and
// whose stroke outlines V-carve (line_drawing.h's stroke_outlines) — exactly like a picture's.
//
// Lines, per mesh edge or face (toward = the view direction, from the model to the viewer):
//  - occluding contours: edges between a front-facing (n·toward > 0) and a back-facing triangle,
//    the mesh form of n·v = 0; boundary edges of open meshes are drawn with them;
//  - creases: edges whose dihedral angle (the angle between the two face normals) exceeds
//    crease_angle_deg, the test of CGAL's detect_sharp_edges;
//  - suggestive contours (DeCarlo, Finkelstein, Rusinkiewicz & Santella 2003, "Suggestive contours
//    for conveying shape"): on front faces, the zero set of the radial curvature κ_r (the normal
//    curvature along w, the view vector projected on the tangent plane) where D_w κ_r > 0, kept
//    where D_w κ_r exceeds suggestive_threshold / ℓ² (ℓ = the bounding-box diagonal). Curvature
//    tensors per vertex by Rusinkiewicz 2004 ("Estimating curvatures and their derivatives on
//    triangle meshes"); D_w κ_r is the derivative of the linearly interpolated κ_r over the face.
// Visibility: a point of a line is visible when, at one of the four samples around it, the
// z-buffer sees nothing or sees no nearer than visibility_tolerance_px × pitch in front of it.
//
// Grid: the projected model is fitted to width_mm (or height_mm) at pitch_mm as the mesh relief
// does, plus a margin of margin_px samples on every side so that strokes on the outline fit.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "basso/base/cancel.h"
#include "basso/base/error.h"
#include "basso/core/gray_image.h"
#include "basso/core/heightfield.h"
#include "basso/core/line_drawing.h"
#include "basso/core/mesh.h"
#include "basso/core/zbuffer.h"

namespace basso {

enum class MeshLineKind : std::uint8_t { contour, boundary, crease, suggestive };
inline constexpr int kMeshLineKinds = 4;

struct MeshLineOptions {
  Vec3d view{0, 0, 1};      // from the model toward the viewer; default +z (looking down)
  std::optional<Vec3d> up;  // up in the drawing; default as in zbuffer.h's make_view_frame

  // Fit of the projected model: width_mm (u extent) or, when 0, height_mm (v extent), mm; exactly
  // one > 0. Default 100 mm wide.
  double width_mm = 100.0;
  double height_mm = 0.0;
  double pitch_mm = 0.1;          // mm per sample (pixel), > 0; default 0.1
  double max_megasamples = 64.0;  // largest grid accepted, millions of samples, > 0
  int margin_px = 4;              // samples added on every side, [0, 1000]; default 4

  bool contours = true;            // occluding contours and boundaries (default on)
  bool creases = true;             // creases (default on)
  bool suggestive = true;          // suggestive contours (default on)
  double crease_angle_deg = 60.0;  // dihedral angle above which an edge is a crease, (0, 180)
  // Suggestive contours are kept where D_w κ_r > suggestive_threshold / ℓ² (ℓ = the bounding-box
  // diagonal, so the test does not change with the model's scale or tessellation): unitless,
  // default 1, range [0, 1e6]; 0 keeps every zero crossing with D_w κ_r > 0.
  double suggestive_threshold = 1.0;
  // Uniform Laplacian smoothing passes (x ← (x + mean of the neighbours) / 2) before extraction,
  // §5.3.4; [0, 1000], default 0. Smoothing rounds creases too.
  int smoothing_passes = 0;
  double visibility_tolerance_px = 2.0;  // depth slack of the hidden-line test, pitches, [0, 100]
  double stroke_width_px = 3.0;          // rendered stroke width, pixels, [1, 50]; §5.3.3: >= 3
  int threads = 0;                       // z-buffer threads, 0 = all; [0, 256]
  CancelToken cancel;                    // polled between steps: cancelled → ErrorCode::cancelled
};

// Every option in range, or invalid_argument naming the field ("crease_angle_deg").
Result<void> validate(const MeshLineOptions& options);

struct MeshLineSegment {
  PixelPoint a, b;  // pixel coordinates of the drawing (x = column, y = row, row 0 = bottom)
  MeshLineKind kind = MeshLineKind::contour;
};

struct MeshLineDrawing {
  GrayImage lines;    // L in [0, 1] (anti-aliased strokes), no mask: strokes may leave the figure
  Heightfield depth;  // the z-buffer in mm, larger = nearer, the nearest point at 0; mask = figure
  std::vector<MeshLineSegment> segments;            // the visible pieces
  std::array<std::size_t, kMeshLineKinds> found{};  // lines found per kind, before visibility
  std::array<std::size_t, kMeshLineKinds> shown{};  // visible pieces per kind
  double mm_per_unit = 0;                           // fit scale
  double median_edge = 0;                           // ē, model units
  double diagonal = 0;                              // ℓ, model units
};

// The line drawing of a cleaned mesh (clean_mesh). Errors: invalid_argument (options, field
// named); bad_format "no triangles", "the view sees nothing" (flat along the view or no sample
// covered); too_large for a grid over max_megasamples; cancelled. An empty drawing (no visible
// line) is not an error here: callers that need lines check `segments`.
Result<MeshLineDrawing> mesh_line_drawing(const Mesh& mesh, const MeshLineOptions& options = {});

}  // namespace basso
