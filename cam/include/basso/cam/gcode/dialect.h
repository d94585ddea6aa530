#pragma once
// The G-code dialect: which controller a program is written for and read as. One name everywhere
// (job spec "dialect", machine files, `basso toolpath --dialect`, the writer and the reader).

#include <string_view>

#include "basso/base/error.h"

namespace basso::cam {

enum class GcodeDialect {
  grbl,      // GRBL 1.1: lines up to 79 characters after dropping spaces/comments, GRBL's subset
  linuxcnc,  // LinuxCNC's RS274/NGC: lines up to 255 characters, G90.1/G64/M6 accepted
};

std::string_view to_string(GcodeDialect dialect);  // "grbl" or "linuxcnc"
// "grbl" or "linuxcnc"; else unsupported naming the two.
Result<GcodeDialect> dialect_from_string(std::string_view name);

}  // namespace basso::cam
