#include "basso/base/json_fields.h"

#include <algorithm>

namespace basso::json_fields {

void add_problem(std::vector<Error>& problems, std::string field, std::string message,
                 ErrorCode code) {
  Error e{code, std::move(message)};
  e.field = std::move(field);
  problems.push_back(std::move(e));
}

std::string field_path(std::string_view path, std::string_view key) {
  if (path.empty()) return std::string(key);
  if (key.empty()) return std::string(path);
  return std::string(path) + "." + std::string(key);
}

void unknown_keys(const Json& j, std::string_view path, std::span<const std::string_view> known,
                  std::vector<Error>& problems, std::string_view message) {
  for (const auto& [key, value] : j.items())
    if (std::find(known.begin(), known.end(), key) == known.end())
      add_problem(problems, field_path(path, key), std::string(message));
}

namespace {

// The value at `key`, or null (and a problem) when present and not accepted.
template <class Accepts>
const Json* typed(const Json& j, const char* key, std::string_view path,
                  std::vector<Error>& problems, Accepts accepts, const char* wanted) {
  auto it = j.find(key);
  if (it == j.end()) return nullptr;
  if (!accepts(*it)) {
    add_problem(problems, field_path(path, key), wanted);
    return nullptr;
  }
  return &*it;
}

// An optional scalar field of type T, accepted when (value.*is)() holds.
template <class T>
bool read_scalar(const Json& j, const char* key, std::string_view path, T& out,
                 std::vector<Error>& problems, bool (Json::*is)() const noexcept,
                 const char* wanted) {
  const Json* v = typed(
      j, key, path, problems, [is](const Json& x) { return (x.*is)(); }, wanted);
  if (v) out = v->get<T>();
  return v != nullptr;
}

}  // namespace

bool read_number(const Json& j, const char* key, std::string_view path, double& out,
                 std::vector<Error>& problems) {
  return read_scalar(j, key, path, out, problems, &Json::is_number, "must be a number");
}

bool read_string(const Json& j, const char* key, std::string_view path, std::string& out,
                 std::vector<Error>& problems) {
  return read_scalar(j, key, path, out, problems, &Json::is_string, "must be a string");
}

bool read_bool(const Json& j, const char* key, std::string_view path, bool& out,
               std::vector<Error>& problems) {
  return read_scalar(j, key, path, out, problems, &Json::is_boolean, "must be true or false");
}

bool read_axes(const Json& j, const char* key, std::string_view path, std::array<double, 3>& out,
               std::vector<Error>& problems) {
  const Json* v = typed(
      j, key, path, problems, [](const Json& x) { return x.is_array() && x.size() == 3; },
      "must be an array of 3 numbers [x, y, z]");
  if (!v) return false;
  bool all = true;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(*v)[i].is_number()) {
      add_problem(problems, field_path(path, key) + "[" + std::to_string(i) + "]",
                  "must be a number");
      all = false;
      continue;
    }
    out[i] = (*v)[i].get<double>();
  }
  return all;
}

bool read_strings(const Json& j, const char* key, std::string_view path,
                  std::vector<std::string>& out, std::vector<Error>& problems) {
  const Json* v = typed(
      j, key, path, problems, [](const Json& x) { return x.is_array(); },
      "must be an array of strings");
  if (!v) return false;
  std::vector<std::string> items;
  for (std::size_t i = 0; i < v->size(); ++i) {
    if (!(*v)[i].is_string()) {
      add_problem(problems, field_path(path, key) + "[" + std::to_string(i) + "]",
                  "must be a string");
      return false;
    }
    items.push_back((*v)[i].get<std::string>());
  }
  out = std::move(items);
  return true;
}

const Json* read_object(const Json& j, const char* key, std::string_view path,
                        std::vector<Error>& problems) {
  return typed(
      j, key, path, problems, [](const Json& x) { return x.is_object(); }, "must be an object");
}

void FieldReader::reject_unknown() {
  const std::size_t before = problems_.size();
  for (const auto& [key, value] : object_.items())
    if (std::find(seen_.begin(), seen_.end(), key) == seen_.end())
      add_problem(problems_, field_path(path_, key), "is not a known field");
  name_file(before);
}

void FieldReader::problem(std::string_view key, std::string message, ErrorCode code) {
  add_problem(problems_, field_path(path_, key), std::move(message), code);
  name_file(problems_.size() - 1);
}

void FieldReader::name_file(std::size_t from) {
  if (file_.empty()) return;
  for (std::size_t i = from; i < problems_.size(); ++i)
    if (problems_[i].file.empty()) problems_[i].file = file_;
}

}  // namespace basso::json_fields
