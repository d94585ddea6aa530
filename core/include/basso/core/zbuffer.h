#pragma once
// Orthographic z-buffer of a mesh's front surface along a view direction (Wang 2011, §4.3: the
// height of the relief is the model's depth along the view). A plain scanline rasteriser: sample
// (r, c) sits at u = origin_u + c·pitch, v = origin_v + r·pitch in the view plane, and its height
// is the largest h = p·toward over the triangles covering it, interpolated exactly (in double) at
// the sample centre; a sample on a shared edge belongs to both triangles. Besides the heights it
// keeps the triangle each sample saw (-1 = background), so callers can get per-sample normals,
// silhouettes or a foreground mask (the sunken-relief code reuses it).
//
// Frame: `toward` points from the model to the viewer (+z = looking down the z axis, the default
// of `basso relief`), `right` × `up` = `toward`; row 0 is the lowest v (Heightfield convention, Y
// up), so the relief reads the way the model is seen.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "basso/base/error.h"
#include "basso/core/mesh.h"

namespace basso {

using Vec3d = std::array<double, 3>;

struct ViewFrame {
  Vec3d right{1, 0, 0};
  Vec3d up{0, 1, 0};
  Vec3d toward{0, 0, 1};  // from the model to the viewer; height = p · toward
};

// An orthonormal frame looking along -toward. `up` is projected onto the view plane; without it,
// +y for views within 45° of ±z and +z otherwise. Errors: invalid_argument for a zero or
// non-finite direction, or an up parallel to the view (field "view" / "up").
Result<ViewFrame> make_view_frame(Vec3d toward, std::optional<Vec3d> up = std::nullopt);

// "+z", "-x", "y" (= "+y"), or "AZ,EL" in degrees: toward = (cos EL cos AZ, cos EL sin AZ, sin EL),
// azimuth from +x towards +y, elevation from the xy plane (so "0,90" = +z). Errors:
// invalid_argument naming `field`.
Result<Vec3d> parse_view_direction(std::string_view text, const char* field = "view");

struct DepthGrid {
  int rows = 0;
  int cols = 0;
  double pitch = 1.0;     // distance between samples, model units (> 0)
  double origin_u = 0.0;  // u (along right) of column 0
  double origin_v = 0.0;  // v (along up) of row 0
};

struct DepthBuffer {
  DepthGrid grid;
  std::vector<float> height;  // rows * cols, model units along toward; lowest float where empty
  std::vector<std::int32_t> triangle;  // rows * cols: the front triangle, -1 = background
  std::size_t covered() const;         // samples with a triangle
};

// The extent of the vertices in the frame (u, v and height ranges), model units.
struct ViewExtent {
  double u_min = 0, u_max = 0, v_min = 0, v_max = 0, h_min = 0, h_max = 0;
};
ViewExtent view_extent(const std::vector<Vec3f>& vertices, const ViewFrame& frame);

// Renders `triangles` over `vertices` onto `grid`, split in row bands over `threads` workers
// (0 = hardware threads). Indices must be < vertices.size() (clean_mesh promises it).
DepthBuffer render_depth(const std::vector<Vec3f>& vertices, const std::vector<Triangle>& triangles,
                         const ViewFrame& frame, const DepthGrid& grid, int threads = 0);

}  // namespace basso
