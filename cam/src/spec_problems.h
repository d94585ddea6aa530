#pragma once
// Private helpers for JSON validation that lists every problem at once (tool library, job spec):
// problems are Errors with their field path (json_fields::add_problem).

#include <cstdio>
#include <string>
#include <vector>

#include "basso/base/error.h"
#include "json_fields.h"

namespace basso::cam::detail {

// "6 mm", "0.25 mm": a length for messages (up to 4 significant digits).
inline std::string mm(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.4g mm", v);
  return buf;
}

// One Error (the first problem's code) listing every problem, one per line: "<field> <message>".
inline Error combine(const std::vector<Error>& problems, const std::string& source,
                     const std::string& what) {
  Error e{problems.empty() ? ErrorCode::internal : problems.front().code, {}};
  e.file = source;
  // The fields are in the message (and in the problem list); Error::field stays empty so
  // to_string() does not name the first one twice.
  e.message = what + ": " + std::to_string(problems.size()) +
              (problems.size() == 1 ? " problem" : " problems");
  for (const auto& p : problems)
    e.message += "\n  " + (p.field.empty() ? std::string() : p.field + " ") + p.message;
  return e;
}

}  // namespace basso::cam::detail
