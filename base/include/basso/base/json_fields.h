#pragma once
// Reading typed, optional fields out of JSON objects while collecting every problem with its
// field path ("operations[0].tool.diameter_mm") instead of stopping at the first: the one field
// reader of the job document (pipeline), the job spec, tool library and machine profiles (cam) and
// bassod's config (server). Messages are the same everywhere: "must be a number", "must be a whole
// number", "must be a string", "must be true or false", "must be an object", "is not a known
// field". Include this header from .cpp files only: nlohmann stays out of the libraries' public
// headers (their *_json.h adapters excepted).

#include <array>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "basso/base/error.h"

namespace basso::json_fields {

using Json = nlohmann::json;

// Appends a problem: `code` (invalid_spec by default) with Error::field = `field`.
void add_problem(std::vector<Error>& problems, std::string field, std::string message,
                 ErrorCode code = ErrorCode::invalid_spec);

// The path of `key` inside the object at `path` ("" = the top level): "operations[0].tool".
std::string field_path(std::string_view path, std::string_view key);

// Every key of `j` that is not in `known` is a problem "<path.key> <message>".
void unknown_keys(const Json& j, std::string_view path, std::span<const std::string_view> known,
                  std::vector<Error>& problems, std::string_view message = "is not a known field");
inline void unknown_keys(const Json& j, std::string_view path,
                         std::initializer_list<std::string_view> known,
                         std::vector<Error>& problems,
                         std::string_view message = "is not a known field") {
  unknown_keys(j, path, std::span(known.begin(), known.size()), problems, message);
}

// Optional fields: an absent key leaves `out` alone and returns false; a value of the wrong type
// is a problem and returns false; otherwise `out` is set and the call returns true.
bool read_number(const Json& j, const char* key, std::string_view path, double& out,
                 std::vector<Error>& problems);
bool read_string(const Json& j, const char* key, std::string_view path, std::string& out,
                 std::vector<Error>& problems);
bool read_bool(const Json& j, const char* key, std::string_view path, bool& out,
               std::vector<Error>& problems);
// A whole number that fits T: "must be a whole number" for anything else, "must be a whole
// number >= 0" for a negative one into an unsigned T, "is out of range" past T's limits.
template <class T>
requires(std::is_integral_v<T> && !std::is_same_v<T, bool>) bool read_int(
    const Json& j, const char* key, std::string_view path, T& out, std::vector<Error>& problems) {
  auto it = j.find(key);
  if (it == j.end()) return false;
  const char* wrong = nullptr;
  if (!it->is_number_integer())
    wrong = "must be a whole number";
  else if (it->is_number_unsigned() ? !std::in_range<T>(it->template get<std::uint64_t>())
                                    : !std::in_range<T>(it->template get<std::int64_t>()))
    wrong = std::is_unsigned_v<T> && !it->is_number_unsigned() ? "must be a whole number >= 0"
                                                               : "is out of range";
  if (wrong) {
    add_problem(problems, field_path(path, key), wrong);
    return false;
  }
  out = it->is_number_unsigned() ? static_cast<T>(it->template get<std::uint64_t>())
                                 : static_cast<T>(it->template get<std::int64_t>());
  return true;
}
// An array of exactly 3 numbers [x, y, z]; a wrong element is a problem at "<key>[i]" and leaves
// that axis alone.
bool read_axes(const Json& j, const char* key, std::string_view path, std::array<double, 3>& out,
               std::vector<Error>& problems);
// An array of strings; any other element is a problem at "<key>[i]" and leaves `out` alone.
bool read_strings(const Json& j, const char* key, std::string_view path,
                  std::vector<std::string>& out, std::vector<Error>& problems);
// The object at `key`, or null: absent, or not an object ("must be an object", a problem).
const Json* read_object(const Json& j, const char* key, std::string_view path,
                        std::vector<Error>& problems);

// The same readers bound to one object: its path and, for files, the file every problem names;
// each key read is remembered, so reject_unknown() flags the rest.
class FieldReader {
 public:
  FieldReader(const Json& object, std::string path, std::vector<Error>& problems,
              std::string file = {})
      : object_(object), path_(std::move(path)), file_(std::move(file)), problems_(problems) {}

  template <class T>
  bool read(const char* key, T& out) {
    const Stamp stamp(*this, key);
    if constexpr (std::is_same_v<T, bool>)
      return read_bool(object_, key, path_, out, problems_);
    else if constexpr (std::is_same_v<T, std::string>)
      return read_string(object_, key, path_, out, problems_);
    else if constexpr (std::is_integral_v<T>)
      return read_int(object_, key, path_, out, problems_);
    else if constexpr (std::is_same_v<T, std::vector<std::string>>)
      return read_strings(object_, key, path_, out, problems_);
    else if constexpr (std::is_same_v<T, std::array<double, 3>>)
      return read_axes(object_, key, path_, out, problems_);
    else {
      double v = 0;
      if (!read_number(object_, key, path_, v, problems_)) return false;
      out = static_cast<T>(v);
      return true;
    }
  }
  const Json* object(const char* key) {
    const Stamp stamp(*this, key);
    return read_object(object_, key, path_, problems_);
  }
  // Keys not read by this reader are problems "is not a known field".
  void reject_unknown();
  // A problem about `key` of this object ("" = the object itself).
  void problem(std::string_view key, std::string message, ErrorCode code = ErrorCode::invalid_spec);
  std::string path(std::string_view key) const { return field_path(path_, key); }

 private:
  // Remembers `key` as read, and names the file in the problems it added.
  struct Stamp {
    Stamp(FieldReader& r, const char* key) : reader(r), before(r.problems_.size()) {
      r.seen_.emplace_back(key);
    }
    ~Stamp() { reader.name_file(before); }
    FieldReader& reader;
    std::size_t before;
  };
  void name_file(std::size_t from);
  const Json& object_;
  std::string path_, file_;
  std::vector<Error>& problems_;
  std::vector<std::string> seen_;
};

}  // namespace basso::json_fields
