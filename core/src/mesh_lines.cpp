// Line drawings from a mesh and a view (mesh_lines.h; Wang 2011 §5.3): feature edges and
// suggestive contours in 3D, the hidden parts dropped against the z-buffer, strokes rendered.
#include "basso/core/mesh_lines.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "mesh_lines_geometry.h"
#include "opencv_kernels.h"
#include "view_grid.h"

namespace basso {
namespace {

using namespace mesh_lines;

std::unexpected<Error> bad(const char* field, std::string message) {
  Error e{ErrorCode::invalid_argument, std::string(field) + " " + std::move(message)};
  e.field = field;
  return std::unexpected(e);
}

bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

struct Projector {
  const ViewFrame& frame;
  const DepthGrid& grid;
  // x, y in samples (pixel coordinates), h along toward in model units.
  Vec3d operator()(const Vec3d& p) const {
    return {(dot(p, frame.right) - grid.origin_u) / grid.pitch,
            (dot(p, frame.up) - grid.origin_v) / grid.pitch, dot(p, frame.toward)};
  }
};

// Visible when one of the four samples around (x, y) sees nothing or sees no nearer than tol.
bool visible(const DepthBuffer& d, double x, double y, double h, double tol) {
  const int c0 = static_cast<int>(std::floor(x)), r0 = static_cast<int>(std::floor(y));
  for (int r = r0; r <= r0 + 1; ++r)
    for (int c = c0; c <= c0 + 1; ++c) {
      if (r < 0 || c < 0 || r >= d.grid.rows || c >= d.grid.cols) continue;
      const std::size_t i = static_cast<std::size_t>(r) * d.grid.cols + c;
      if (d.triangle[i] < 0 || d.height[i] <= h + tol) return true;
    }
  return false;
}

// The visible pieces of a projected line, sampled every half pixel.
void visible_pieces(const Vec3d& a, const Vec3d& b, MeshLineKind kind, const DepthBuffer& d,
                    double tol, std::vector<MeshLineSegment>& out) {
  const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
  if (!(len > 1e-6)) return;  // seen end-on: a point, not a stroke
  const int n = std::max(1, static_cast<int>(std::ceil(len / 0.5)));
  auto at = [&](int k, int i) { return a[i] + (b[i] - a[i]) * k / n; };
  int start = -1;
  for (int k = 0; k <= n + 1; ++k) {
    const bool v = k <= n && visible(d, at(k, 0), at(k, 1), at(k, 2), tol);
    if (v && start < 0) start = k;
    if (!v && start >= 0) {
      const int end = k - 1;
      if (end > start)
        out.push_back({{at(start, 0), at(start, 1)}, {at(end, 0), at(end, 1)}, kind});
      start = -1;
    }
  }
}

Heightfield depth_field(const DepthBuffer& d, double pitch_mm, double mm_per_unit) {
  Heightfield f(d.grid.rows, d.grid.cols, pitch_mm, 0.0f);
  f.mask.assign(f.size(), 0);
  float top = 0;
  bool any = false;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (d.triangle[i] >= 0) top = any ? std::max(top, d.height[i]) : d.height[i], any = true;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (d.triangle[i] >= 0) {
      f.mask[i] = 1;
      f.heights[i] = static_cast<float>((double(d.height[i]) - top) * mm_per_unit);
    }
  return f;
}

}  // namespace

Result<void> validate(const MeshLineOptions& o) {
  if (!(in(o.width_mm, 0, 1e6) && in(o.height_mm, 0, 1e6)) || (o.width_mm > 0) == (o.height_mm > 0))
    return bad(o.width_mm > 0 ? "height_mm" : "width_mm",
               "must be the only size given: exactly one of width_mm and height_mm > 0 mm");
  if (!in(o.pitch_mm, 0, 1e4) || o.pitch_mm <= 0)
    return bad("pitch_mm", "must be in (0, 10000] mm");
  if (!in(o.max_megasamples, 0, 1e6) || o.max_megasamples <= 0)
    return bad("max_megasamples", "must be > 0");
  if (o.margin_px < 0 || o.margin_px > 1000) return bad("margin_px", "must be in [0, 1000]");
  if (!in(o.crease_angle_deg, 0, 180) || o.crease_angle_deg <= 0 || o.crease_angle_deg >= 180)
    return bad("crease_angle_deg", "must be in (0, 180) degrees");
  if (!in(o.suggestive_threshold, 0, 1e6))
    return bad("suggestive_threshold", "must be in [0, 1000000]");
  if (o.smoothing_passes < 0 || o.smoothing_passes > 1000)
    return bad("smoothing_passes", "must be in [0, 1000]");
  if (!in(o.visibility_tolerance_px, 0, 100))
    return bad("visibility_tolerance_px", "must be in [0, 100] pitches");
  if (!in(o.stroke_width_px, 1, 50)) return bad("stroke_width_px", "must be in [1, 50] pixels");
  if (o.threads < 0 || o.threads > 256) return bad("threads", "must be in [0, 256]");
  if (!o.contours && !o.creases && !o.suggestive)
    return bad("contours",
               "nothing to draw: contours, creases and suggestive contours are all off");
  if (auto f = make_view_frame(o.view, o.up); !f) return std::unexpected(f.error());
  return {};
}

Result<MeshLineDrawing> mesh_line_drawing(const Mesh& mesh, const MeshLineOptions& o) {
  if (auto ok = validate(o); !ok) return std::unexpected(ok.error());
  if (mesh.triangles.empty()) return fail(ErrorCode::bad_format, "no triangles");
  auto frame = make_view_frame(o.view, o.up);
  if (!frame) return std::unexpected(frame.error());
  const std::vector<Vec3f> vertices = laplacian_smoothed(mesh, o.smoothing_passes);
  const Mesh shape{vertices, mesh.triangles};
  auto fit = fit_view_grid(view_extent(vertices, *frame), {.width_mm = o.width_mm,
                                                           .height_mm = o.height_mm,
                                                           .pitch_mm = o.pitch_mm,
                                                           .max_megasamples = o.max_megasamples,
                                                           .margin_px = o.margin_px,
                                                           .what = "drawing"});
  if (!fit) return std::unexpected(fit.error());
  const DepthBuffer depth = render_depth(vertices, mesh.triangles, *frame, fit->grid, o.threads);
  if (depth.covered() == 0)
    return fail(ErrorCode::bad_format,
                "the view sees nothing: no sample of the grid covers the model (empty mask)");
  if (o.cancel.cancelled()) return fail(ErrorCode::cancelled, "cancelled after the z-buffer");

  MeshLineDrawing out;
  const EdgeTable edges = edge_table(shape);
  out.median_edge = median_edge_length(shape, edges);
  std::vector<Line3> lines = feature_edges(shape, edges, frame->toward, o);
  if (o.suggestive) {
    out.diagonal = bounding_box(shape).diagonal();
    const double threshold = o.suggestive_threshold / (out.diagonal * out.diagonal);
    std::vector<Line3> s = suggestive_contours(shape, edges, frame->toward, threshold);
    lines.insert(lines.end(), s.begin(), s.end());
  }
  if (o.cancel.cancelled()) return fail(ErrorCode::cancelled, "cancelled after the extraction");

  const Projector project{*frame, fit->grid};
  const double tol = o.visibility_tolerance_px * fit->grid.pitch;
  for (const Line3& l : lines) {
    ++out.found[static_cast<int>(l.kind)];
    const std::size_t before = out.segments.size();
    visible_pieces(project(l.a), project(l.b), l.kind, depth, tol, out.segments);
    out.shown[static_cast<int>(l.kind)] += out.segments.size() - before;
  }
  auto kernels = detail::opencv_kernels();
  if (!kernels) return std::unexpected(kernels.error());
  out.lines =
      (*kernels)->render_strokes(out.segments, fit->grid.rows, fit->grid.cols, o.stroke_width_px);
  out.depth = depth_field(depth, fit->pitch_mm, fit->mm_per_unit);
  out.mm_per_unit = fit->mm_per_unit;
  return out;
}

}  // namespace basso
