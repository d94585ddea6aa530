#pragma once
// Private: reading typed, optional fields out of a JSON object while collecting every problem
// (with its JSON path) instead of stopping at the first. Shared by the machine profile, the tool
// objects (tool library and job spec) and the job spec. nlohmann stays inside cam/src.

#include <array>
#include <initializer_list>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "spec_problems.h"

namespace basso::cam::detail {

// The JSON path of `key` inside the object at `path` ("" = the top level): "operations[0].tool".
std::string field_path(const std::string& path, std::string_view key);

// Every key of `j` that is not in `known` is a problem "<path.key> <message>".
void unknown_keys(const nlohmann::json& j, const std::string& path,
                  std::initializer_list<std::string_view> known, Problems& problems,
                  std::string_view message = "is not a known field");

// Optional fields: an absent key leaves `out` alone and returns false; a value of the wrong type
// is a problem ("must be a number", "must be a whole number", "must be a string", "must be true
// or false") and returns false; otherwise `out` is set and the call returns true.
bool read_number(const nlohmann::json& j, const char* key, const std::string& path, double& out,
                 Problems& problems);
bool read_int(const nlohmann::json& j, const char* key, const std::string& path, int& out,
              Problems& problems);
bool read_string(const nlohmann::json& j, const char* key, const std::string& path,
                 std::string& out, Problems& problems);
bool read_bool(const nlohmann::json& j, const char* key, const std::string& path, bool& out,
               Problems& problems);
// An array of exactly 3 numbers [x, y, z]; a wrong element is a problem at "<key>[i]" and leaves
// that axis alone.
bool read_axes(const nlohmann::json& j, const char* key, const std::string& path,
               std::array<double, 3>& out, Problems& problems);

}  // namespace basso::cam::detail
