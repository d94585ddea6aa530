#pragma once
// The sunken kinds of `basso relief` (thesis ch. 5): --kind sunken-lines and --kind sunken.

#include <span>
#include <string>

#include "basso/core/bas_relief.h"
#include "basso/core/gray_image.h"
#include "basso/core/heightfield.h"

namespace basso::cli {

enum class ReliefKind { bas, sunken_lines, sunken };

// "bas" (default), "sunken-lines" or "sunken"; anything else names --kind in the error.
Result<ReliefKind> relief_kind_from(const std::string& name);

// The sunken relief of the resampled picture: engraved lines z = −depth·L of its line drawing, or
// (kind sunken, a depth map: options.mode must be depth) the smooth sunken relief of the depth
// map with its own line drawing (Canny) as the line term. Background exactly 0, all <= 0.
Result<Heightfield> make_sunken(ReliefKind kind, const GrayImage& samples,
                                const BasReliefOptions& options);

// True when the arguments ask for --kind sunken or sunken-lines (either spelling).
bool asks_sunken_kind(std::span<const std::string> args);
// The sunken kinds of a 3D model (relief_sunken_mesh.cpp): its line drawing through the view.
int run_mesh_sunken(std::span<const std::string> args);

}  // namespace basso::cli
