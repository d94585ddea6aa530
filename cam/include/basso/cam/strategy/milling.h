#pragma once
// Vocabulary shared by the machining strategies (raster, roughing, waterline).

#include <string_view>

#include "basso/base/error.h"

namespace basso::cam {

// Which way the tool moves along its passes. With an M3 (clockwise) spindle, climb milling keeps
// the material being cut on the cutter's right: G41-style, clockwise around islands.
enum class CutDirection {
  zigzag,        // alternate directions, no link retract between passes when it is safe
  climb,         // one-way, climb milling
  conventional,  // one-way, conventional milling
};

// Where a finishing strategy cuts (Vectric's "machining limit boundary"): over the whole field, or
// only where the cutter reaches the part — the samples inside the relief's mask (a relief with
// a background). Without a mask the two are the same.
enum class MachiningBoundary {
  stock,   // everywhere, background included (it is cut down to its level too)
  relief,  // only where the cutter, with the allowance, touches a sample inside the mask
};

std::string_view to_string(CutDirection cut);
// "zigzag", "climb", "conventional".
Result<CutDirection> cut_direction_from_string(std::string_view name);

}  // namespace basso::cam
