// The sunken kinds of a mesh job (mesh_sunken.h): the model's line drawing (core/mesh_lines.h),
// then the engraved-line or the smooth sunken relief (core/sunken_relief.h), as `basso relief
// MODEL --kind sunken-lines|sunken` makes them.
#include "mesh_sunken.h"

#include <algorithm>

namespace basso::pipeline::detail {

Result<MeshReliefResult> make_mesh_sunken(const Mesh& mesh, const MeshSunkenSpec& spec,
                                          double max_megasamples, const CancelToken& cancel,
                                          MeshSunkenReport& report) {
  MeshLineOptions lo = spec.lines;
  lo.max_megasamples = max_megasamples;
  lo.cancel = cancel;
  auto drawing = mesh_line_drawing(mesh, lo);
  if (!drawing) return std::unexpected(drawing.error());
  report.kind = spec.kind;
  report.shown = drawing->shown;
  MeshReliefResult out;
  if (spec.kind == MeshSunkenKind::lines) {
    if (drawing->segments.empty())
      return fail(ErrorCode::bad_format,
                  "the line drawing is empty: no visible contour, crease or suggestive contour "
                  "from this view (try another mesh_relief.view or a lower crease_deg)");
    auto field = engraved_line_relief(drawing->lines, spec.depth_mm, drawing->depth.pitch_mm);
    if (!field) return std::unexpected(field.error());
    out.field = std::move(*field);
  } else {
    SunkenReliefOptions so;
    so.depth_mm = spec.depth_mm;
    so.threads = lo.threads;
    so.cancel = cancel;
    auto relief = smooth_sunken_relief(drawing->depth, drawing->lines, so);
    if (!relief) return std::unexpected(relief.error());
    report.energies = std::move(relief->energies);
    out.field = std::move(relief->relief);
  }
  const Heightfield& d = drawing->depth;
  float lowest = 0;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d.mask[i]) lowest = std::min(lowest, d.heights[i]), ++out.foreground;
  out.depth_mm = spec.depth_mm;
  out.model_depth_mm = -lowest;  // the z-buffer's nearest point is at 0
  out.mm_per_unit = drawing->mm_per_unit;
  return out;
}

}  // namespace basso::pipeline::detail
