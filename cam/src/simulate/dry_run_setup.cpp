// Dry-run set-up: option checks and the cutter shapes of a toolpath's operations.

#include "simulate/dry_run_setup.h"

#include <cmath>

namespace basso::cam::detail {

Result<void> check_options(const DryRunOptions& o) {
  auto bad = [](const char* field, const char* what) -> Result<void> {
    Error e{ErrorCode::invalid_argument, what};
    e.field = field;
    return std::unexpected(e);
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(o.stock.size_x_mm)) return bad("stock.size_x_mm", "must be a number > 0");
  if (!positive(o.stock.size_y_mm)) return bad("stock.size_y_mm", "must be a number > 0");
  if (!positive(o.stock.thickness_mm)) return bad("stock.thickness_mm", "must be a number > 0");
  if (!positive(o.stock.pitch_mm)) return bad("stock.pitch_mm", "must be a number > 0");
  if (!std::isfinite(o.stock.origin_x_mm) || !std::isfinite(o.stock.origin_y_mm) ||
      !std::isfinite(o.stock.top_z_mm))
    return bad("stock.origin_x_mm", "stock origin and top must be finite");
  if (!positive(o.chord_tolerance_mm)) return bad("chord_tolerance_mm", "must be a number > 0");
  if (!(o.tolerance_mm >= 0)) return bad("tolerance_mm", "must be a number >= 0");
  if (!positive(o.plunge_limit_mm)) return bad("plunge_limit_mm", "must be a number > 0");
  if (!(o.rapid_clearance_mm >= 0)) return bad("rapid_clearance_mm", "must be a number >= 0");
  return {};
}

Result<Cutters> cutters_of(const Toolpath& toolpath, const Tool* override) {
  Cutters c;
  const std::size_t n = toolpath.operations.size();
  for (std::size_t i = 0; i < (override ? 1 : n); ++i) {
    const Tool& tool = override ? *override : toolpath.operations[i].tool;
    std::size_t k = 0;
    while (k < c.tools.size() && !(*c.tools[k] == tool)) ++k;
    if (k == c.tools.size()) {
      if (auto t = validate(tool); !t) {
        Error e = t.error();
        if (!override)
          e.message = "operations[" + std::to_string(i) + "] ('" + toolpath.operations[i].name +
                      "'): " + e.message;
        return std::unexpected(std::move(e));
      }
      c.tools.push_back(&tool);
      c.shapes.emplace_back(tool);
    }
    c.op_shape.push_back(static_cast<std::uint32_t>(k));
  }
  if (override) c.op_shape.assign(n, 0);
  return c;
}

}  // namespace basso::cam::detail
