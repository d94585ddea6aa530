#pragma once
// Private helpers for JSON validation that lists every problem at once (tool library, job spec).

#include <cstdio>
#include <string>
#include <vector>

#include "basso/base/error.h"

namespace basso::cam::detail {

// Collects problems as invalid_spec errors with a JSON field path.
struct Problems {
  std::vector<Error> list;
  void add(std::string field, std::string message) {
    Error e{ErrorCode::invalid_spec, std::move(message)};
    e.field = std::move(field);
    list.push_back(std::move(e));
  }
  bool empty() const { return list.empty(); }
};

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
