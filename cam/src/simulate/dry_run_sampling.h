#pragma once
// Private: bilinear sampling of a heightfield at a program XY point.

#include <optional>

#include "basso/core/heightfield.h"

namespace basso::cam::detail {

// nullopt when (x, y) lies outside the field's samples.
std::optional<double> sample_bilinear(const Heightfield& field, double x_mm, double y_mm);

}  // namespace basso::cam::detail
