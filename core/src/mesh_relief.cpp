// Bas and high reliefs from a mesh by 3D unsharp masking (mesh_relief.h; Wang 2011 ch. 4).
#include "basso/core/mesh_relief.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "basso/base/parallel.h"
#include "basso/core/bas_relief.h"
#include "basso/core/mesh_smooth.h"
#include "view_grid.h"

namespace basso {
namespace {

std::unexpected<Error> bad(const char* field, std::string message) {
  Error e{ErrorCode::invalid_argument, std::move(message)};
  e.field = field;
  return std::unexpected(e);
}

bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

// body(begin, end) over contiguous bands of [0, n) on the current executor's workers (at most
// `threads`, 0 = no limit); every sample's result depends on that sample alone, so the split
// does not change it.
template <class Body>
void for_each_band(std::size_t n, int threads, const Body& body) {
  parallel_for(static_cast<int>(n),
               [&](int begin, int end, int) {
                 body(static_cast<std::size_t>(begin), static_cast<std::size_t>(end));
               },
               {.max_workers = threads, .min_items_per_worker = 1 << 16});
}

double default_sf(MeshReliefKind kind) { return kind == MeshReliefKind::bas ? 0.02 : 0.6; }

}  // namespace

Result<MeshReliefOptions> validate(MeshReliefOptions o) {
  if (!(in(o.width_mm, 0, 1e6) && in(o.height_mm, 0, 1e6)) || (o.width_mm > 0) == (o.height_mm > 0))
    return bad(o.width_mm > 0 ? "height_mm" : "width_mm",
               "give exactly one of width_mm and height_mm, > 0 mm");
  if (!in(o.pitch_mm, 1e-6, 1e4) || o.pitch_mm <= 0)
    return bad("pitch_mm", "must be in (0, 10000] mm");
  if (!in(o.max_megasamples, 1e-6, 1e6)) return bad("max_megasamples", "must be > 0");
  if (!in(o.smoothing, 1e-12, 1e4)) return bad("smoothing", "must be in (0, 10000]");
  if (!in(o.lambda, 0, 10)) return bad("lambda", "must be in [0, 10]");
  if (!in(o.beta, 1e-12, 1)) return bad("beta", "must be in (0, 1]");
  if (!in(o.a, 1e-12, 1)) return bad("a", "must be in (0, 1]");
  if (!in(o.sf, 0, 10)) return bad("sf", "must be in [0, 10] (0 = the kind's default)");
  if (!in(o.depth_mm, 0, 1e4)) return bad("depth_mm", "must be in [0, 10000] mm (0 = from sf)");
  if (o.threads < 0 || o.threads > 256) return bad("threads", "must be in [0, 256]");
  if (auto f = make_view_frame(o.view, o.up); !f) return std::unexpected(f.error());
  return o;
}

Result<MeshReliefResult> make_mesh_relief(const Mesh& mesh, const MeshReliefOptions& options) {
  auto valid = validate(options);
  if (!valid) return std::unexpected(valid.error());
  const MeshReliefOptions& o = *valid;
  if (mesh.triangles.empty()) return fail(ErrorCode::bad_format, "no triangles");
  auto frame = make_view_frame(o.view, o.up);
  if (!frame) return std::unexpected(frame.error());
  MeshReliefResult out;

  // §4.2: M_smooth and 3D unsharp masking X' = X + λ(X − X_s).
  std::vector<Vec3f> sharp = mesh.vertices;
  if (o.lambda > 0) {
    MeshSmoothStats stats;
    auto smooth =
        smooth_mesh(mesh, {.s = o.smoothing, .threads = o.threads, .cancel = o.cancel}, &stats);
    if (!smooth) return std::unexpected(smooth.error());
    for_each_band(sharp.size(), o.threads, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        for (int k = 0; k < 3; ++k)
          sharp[i][k] = static_cast<float>(
              mesh.vertices[i][k] + o.lambda * (double(mesh.vertices[i][k]) - (*smooth)[i][k]));
    });
    out.cg_iterations = *std::max_element(stats.iterations.begin(), stats.iterations.end());
  }
  if (o.cancel.cancelled()) return fail(ErrorCode::cancelled, "cancelled after smoothing");

  // §4.3: heights along the view.
  auto fit = fit_view_grid(view_extent(sharp, *frame), {.width_mm = o.width_mm,
                                                        .height_mm = o.height_mm,
                                                        .pitch_mm = o.pitch_mm,
                                                        .max_megasamples = o.max_megasamples});
  if (!fit) return std::unexpected(fit.error());
  const DepthBuffer depth = render_depth(sharp, mesh.triangles, *frame, fit->grid, o.threads);
  if (o.cancel.cancelled()) return fail(ErrorCode::cancelled, "cancelled after the z-buffer");
  float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
  std::mutex merge;
  for_each_band(depth.height.size(), o.threads, [&](std::size_t begin, std::size_t end) {
    float band_lo = std::numeric_limits<float>::max(),
          band_hi = std::numeric_limits<float>::lowest();
    for (std::size_t i = begin; i < end; ++i)
      if (depth.triangle[i] >= 0) {
        band_lo = std::min(band_lo, depth.height[i]);
        band_hi = std::max(band_hi, depth.height[i]);
      }
    const std::scoped_lock lock(merge);  // min and max: the same in any order
    lo = std::min(lo, band_lo);
    hi = std::max(hi, band_hi);
  });
  if (lo > hi)
    return fail(ErrorCode::bad_format,
                "the view sees nothing: no sample of the grid covers the model (empty mask)");
  out.mm_per_unit = fit->mm_per_unit;
  out.model_depth_mm = (double(hi) - lo) * fit->mm_per_unit;
  const double sf = o.sf > 0 ? o.sf : default_sf(o.kind);
  if (out.model_depth_mm <= 0 && o.depth_mm <= 0)
    return fail(ErrorCode::bad_format,
                "the model is flat along the view: no depth to scale (give depth_mm)");
  out.depth_mm = o.depth_mm > 0 ? o.depth_mm : sf * out.model_depth_mm;
  out.sf = out.model_depth_mm > 0 ? out.depth_mm / out.model_depth_mm : 0;

  Heightfield& field = out.field;
  field =
      Heightfield(fit->grid.rows, fit->grid.cols, fit->pitch_mm, static_cast<float>(-out.depth_mm));
  field.mask.resize(field.size());
  for_each_band(field.size(), o.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) field.mask[i] = depth.triangle[i] >= 0;
  });
  out.foreground = depth.covered();
  const double range = double(hi) - lo;

  if (o.method == MeshReliefMethod::gradient && range > 0) {
    GrayImage image(field.rows, field.cols, 0.0f);
    image.mask = field.mask;
    for (std::size_t i = 0; i < field.size(); ++i)
      if (field.mask[i])
        image.values[i] = static_cast<float>((double(depth.height[i]) - lo) / range);
    BasReliefOptions b;
    b.mode = ReliefMode::depth;
    b.depth_mm = out.depth_mm;
    b.pitch_mm = fit->pitch_mm;
    b.threads = o.threads;
    b.cancel = o.cancel;
    auto relief = make_bas_relief(image, b);
    if (!relief) return std::unexpected(relief.error());
    field.heights = std::move(relief->heights);
    return out;
  }
  // §4.4: h' = SF·sgn(h)·a^(1−β)·|h|^β about the middle of the range, h in units of the range, so
  // the result spans exactly depth_mm; the highest point at 0.
  const double mid = 0.5 * (double(hi) + lo), a_power = std::pow(o.a, 1 - o.beta);
  auto f = [&](double h) { return (h < 0 ? -1.0 : 1.0) * a_power * std::pow(std::abs(h), o.beta); };
  const double f_top = f(0.5), f_span = 2 * f_top;
  for_each_band(field.size(), o.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      if (!field.mask[i]) continue;
      const double h = range > 0 ? (double(depth.height[i]) - mid) / range : 0.5;
      field.heights[i] = static_cast<float>(out.depth_mm * (f(h) - f_top) / f_span);
    }
  });
  return out;
}

}  // namespace basso
