#pragma once
// Which finishing tool a tool-aware relief (BasReliefOptions::tool_radius_mm) is shaped for: the
// radius of the ball at a tool's tip, the part of the cutter that carves a relief's hollows.

#include <optional>

#include "basso/cam/job_spec.h"
#include "basso/cam/tool.h"

namespace basso::cam {

// Ball nose: its radius; tapered ball: its tip ball's radius (the cone above it is steeper than
// any hollow the tip fits in, so the tip sets the limit). Flat, bull and V-bit tools have no
// ball tip: nullopt.
std::optional<double> ball_tip_radius_mm(const Tool& tool);

// The finishing operation of a job: the last raster or waterline operation (roughing is not
// finishing); nullptr when the job has none.
const OperationSpec* finishing_operation(const JobSpec& job);

}  // namespace basso::cam
