#include "json_fields.h"

namespace basso::cam::detail {

using nlohmann::json;

std::string field_path(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

void unknown_keys(const json& j, const std::string& path,
                  std::initializer_list<std::string_view> known, Problems& problems,
                  std::string_view message) {
  for (const auto& [key, value] : j.items()) {
    bool is_known = false;
    for (auto k : known) is_known = is_known || key == k;
    if (!is_known) problems.add(field_path(path, key), std::string(message));
  }
}

namespace {

// The value at `key`, or null (and a problem) when present with the wrong type.
template <class Accepts>
const json* typed(const json& j, const char* key, const std::string& path, Problems& problems,
                  Accepts accepts, const char* wanted) {
  auto it = j.find(key);
  if (it == j.end()) return nullptr;
  if (!accepts(*it)) {
    problems.add(field_path(path, key), wanted);
    return nullptr;
  }
  return &*it;
}

// An optional scalar field of type T, accepted when (value.*is)() holds.
template <class T>
bool read_scalar(const json& j, const char* key, const std::string& path, T& out,
                 Problems& problems, bool (json::*is)() const noexcept, const char* wanted) {
  const json* v = typed(
      j, key, path, problems, [is](const json& x) { return (x.*is)(); }, wanted);
  if (v) out = v->get<T>();
  return v != nullptr;
}

}  // namespace

bool read_number(const json& j, const char* key, const std::string& path, double& out,
                 Problems& problems) {
  return read_scalar(j, key, path, out, problems, &json::is_number, "must be a number");
}

bool read_int(const json& j, const char* key, const std::string& path, int& out,
              Problems& problems) {
  return read_scalar(j, key, path, out, problems, &json::is_number_integer,
                     "must be a whole number");
}

bool read_string(const json& j, const char* key, const std::string& path, std::string& out,
                 Problems& problems) {
  return read_scalar(j, key, path, out, problems, &json::is_string, "must be a string");
}

bool read_bool(const json& j, const char* key, const std::string& path, bool& out,
               Problems& problems) {
  return read_scalar(j, key, path, out, problems, &json::is_boolean, "must be true or false");
}

bool read_axes(const json& j, const char* key, const std::string& path, std::array<double, 3>& out,
               Problems& problems) {
  const json* v = typed(
      j, key, path, problems, [](const json& x) { return x.is_array() && x.size() == 3; },
      "must be an array of 3 numbers [x, y, z]");
  if (!v) return false;
  bool all = true;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(*v)[i].is_number()) {
      problems.add(field_path(path, key) + "[" + std::to_string(i) + "]", "must be a number");
      all = false;
      continue;
    }
    out[i] = (*v)[i].get<double>();
  }
  return all;
}

}  // namespace basso::cam::detail
