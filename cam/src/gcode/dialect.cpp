#include "basso/cam/gcode/dialect.h"

#include <string>

namespace basso::cam {

std::string_view to_string(GcodeDialect d) { return d == GcodeDialect::grbl ? "grbl" : "linuxcnc"; }

Result<GcodeDialect> dialect_from_string(std::string_view name) {
  if (name == "grbl") return GcodeDialect::grbl;
  if (name == "linuxcnc") return GcodeDialect::linuxcnc;
  return fail(ErrorCode::unsupported,
              "unknown G-code dialect '" + std::string(name) + "' (expected grbl or linuxcnc)");
}

}  // namespace basso::cam
