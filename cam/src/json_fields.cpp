#include "json_fields.h"

namespace basso::cam::detail {

using nlohmann::json;

std::string field_path(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

void unknown_keys(const json& j, const std::string& path, std::initializer_list<std::string_view> known,
                  Problems& problems, std::string_view message) {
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

}  // namespace

bool read_number(const json& j, const char* key, const std::string& path, double& out, Problems& problems) {
  const json* v = typed(j, key, path, problems, [](const json& x) { return x.is_number(); }, "must be a number");
  if (v) out = v->get<double>();
  return v != nullptr;
}

bool read_int(const json& j, const char* key, const std::string& path, int& out, Problems& problems) {
  const json* v =
      typed(j, key, path, problems, [](const json& x) { return x.is_number_integer(); }, "must be a whole number");
  if (v) out = v->get<int>();
  return v != nullptr;
}

bool read_string(const json& j, const char* key, const std::string& path, std::string& out, Problems& problems) {
  const json* v = typed(j, key, path, problems, [](const json& x) { return x.is_string(); }, "must be a string");
  if (v) out = v->get<std::string>();
  return v != nullptr;
}

bool read_bool(const json& j, const char* key, const std::string& path, bool& out, Problems& problems) {
  const json* v =
      typed(j, key, path, problems, [](const json& x) { return x.is_boolean(); }, "must be true or false");
  if (v) out = v->get<bool>();
  return v != nullptr;
}

bool read_axes(const json& j, const char* key, const std::string& path, std::array<double, 3>& out,
               Problems& problems) {
  const json* v = typed(j, key, path, problems, [](const json& x) { return x.is_array() && x.size() == 3; },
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
