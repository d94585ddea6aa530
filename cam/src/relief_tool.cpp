// ball_tip_radius_mm and finishing_operation (basso/cam/relief_tool.h).
#include "basso/cam/relief_tool.h"

namespace basso::cam {

std::optional<double> ball_tip_radius_mm(const Tool& tool) {
  switch (tool.kind) {
    case ToolKind::ball:
      return tool.radius_mm();
    case ToolKind::tapered_ball:
      return tool.tip_diameter_mm / 2.0;
    case ToolKind::flat:
    case ToolKind::bull:
    case ToolKind::vbit:
      break;
  }
  return std::nullopt;
}

const OperationSpec* finishing_operation(const JobSpec& job) {
  for (auto it = job.operations.rbegin(); it != job.operations.rend(); ++it)
    if (it->strategy != Strategy::rough) return &*it;
  return nullptr;
}

}  // namespace basso::cam
