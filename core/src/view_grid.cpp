// The grid rule shared by the mesh relief and the mesh line drawing (view_grid.h).
#include "view_grid.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace basso {

Result<ViewGrid> fit_view_grid(const ViewExtent& e, const ViewGridRequest& r) {
  const double eu = e.u_max - e.u_min, ev = e.v_max - e.v_min;
  if (!(eu > 0) || !(ev > 0))
    return fail(ErrorCode::bad_format,
                "the view sees nothing: the model is flat or a line seen along this view");
  const bool by_width = r.width_mm > 0;
  const double size_mm = by_width ? r.width_mm : r.height_mm;
  const double extent = by_width ? eu : ev;
  const double steps = std::round(size_mm / r.pitch_mm);
  const double n = steps + 2.0 * r.margin_px;
  const double other = (by_width ? ev : eu) * (steps / extent) + 2.0 * r.margin_px;
  if ((n + 1) * (other + 1) > r.max_megasamples * 1e6 || n + 1 > 1e6 || other + 1 > 1e6)
    return fail(ErrorCode::too_large, std::string("the ") + r.what + " would have about " +
                                          std::to_string((n + 1) * (other + 1) / 1e6) +
                                          " million samples, over the limit of " +
                                          std::to_string(r.max_megasamples));
  ViewGrid f;
  const int fitted = std::max(2, static_cast<int>(steps) + 1);
  f.grid.pitch = extent / (fitted - 1);
  const int rest =
      std::max(1, static_cast<int>(std::round((by_width ? ev : eu) / f.grid.pitch)) + 1);
  f.grid.cols = (by_width ? fitted : rest) + 2 * r.margin_px;
  f.grid.rows = (by_width ? rest : fitted) + 2 * r.margin_px;
  f.grid.origin_u = e.u_min - r.margin_px * f.grid.pitch;
  f.grid.origin_v = e.v_min - r.margin_px * f.grid.pitch;
  f.pitch_mm = size_mm / (fitted - 1);
  f.mm_per_unit = f.pitch_mm / f.grid.pitch;
  return f;
}

}  // namespace basso
