#include "basso/cam/strategy/milling.h"

#include <string>

namespace basso::cam {

std::string_view to_string(CutDirection cut) {
  switch (cut) {
    case CutDirection::zigzag:
      return "zigzag";
    case CutDirection::climb:
      return "climb";
    case CutDirection::conventional:
      return "conventional";
  }
  return "zigzag";
}

Result<CutDirection> cut_direction_from_string(std::string_view name) {
  for (auto c : {CutDirection::zigzag, CutDirection::climb, CutDirection::conventional})
    if (name == to_string(c)) return c;
  return fail(ErrorCode::invalid_argument, "unknown cut direction '" + std::string(name) +
                                               "' (expected zigzag, climb or conventional)");
}

}  // namespace basso::cam
