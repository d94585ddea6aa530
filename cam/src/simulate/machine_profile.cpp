#include "basso/cam/simulate/machine_profile.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "basso/base/file_io.h"
#include "json_fields.h"

namespace basso::cam {
namespace {

using detail::add_problem;
using nlohmann::json;

// One invalid_spec Error: "machine profile: <field> <message>; ..." naming the first field.
std::unexpected<Error> profile_error(const std::vector<Error>& p, std::string_view file) {
  std::string message;
  for (const auto& problem : p) {
    if (!message.empty()) message += "; ";
    message += problem.field + " " + problem.message;
  }
  Error e{ErrorCode::invalid_spec, "machine profile: " + message, std::string(file)};
  e.field = p.front().field;
  return std::unexpected(std::move(e));
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

void check_axes(std::vector<Error>& p, const char* field, const std::array<double, 3>& values) {
  for (std::size_t i = 0; i < 3; ++i)
    if (!positive(values[i]))
      add_problem(p, std::string(field) + "[" + std::to_string(i) + "]", "must be a number > 0");
}

void validate_into(std::vector<Error>& p, const MachineProfile& m) {
  if (m.name.empty()) add_problem(p, "name", "must not be empty");
  check_axes(p, "max_rate_mm_per_min", m.max_rate_mm_per_min);
  check_axes(p, "accel_mm_per_s2", m.accel_mm_per_s2);
  check_axes(p, "travel_mm", m.travel_mm);
  if (!positive(m.junction_deviation_mm))
    add_problem(p, "junction_deviation_mm", "must be a number > 0");
  if (!positive(m.arc_tolerance_mm)) add_problem(p, "arc_tolerance_mm", "must be a number > 0");
  if (m.planner_blocks < 1 || m.planner_blocks > 1000)
    add_problem(p, "planner_blocks", "must be between 1 and 1000");
  if (m.rx_buffer_bytes < 16 || m.rx_buffer_bytes > 1 << 20)
    add_problem(p, "rx_buffer_bytes", "must be between 16 and 1048576");
  if (!positive(m.minimum_feed_mm_per_min))
    add_problem(p, "minimum_feed_mm_per_min", "must be a number > 0");
  if (!std::isfinite(m.minimum_junction_speed_mm_per_min) ||
      m.minimum_junction_speed_mm_per_min < 0)
    add_problem(p, "minimum_junction_speed_mm_per_min", "must be a number >= 0");
}

}  // namespace

Result<MachineProfile> validate(MachineProfile profile) {
  std::vector<Error> p;
  validate_into(p, profile);
  if (!p.empty()) return profile_error(p, {});
  return profile;
}

Result<MachineProfile> parse_machine_profile(std::string_view text, std::string_view file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    return fail(ErrorCode::parse_error,
                std::string("machine profile is not valid JSON: ") + e.what(), std::string(file));
  } catch (const json::out_of_range&) {  // a number like 1e400 (issue 18, as the heightmap sidecar)
    return fail(ErrorCode::parse_error, "machine profile has a number out of the range of a double",
                std::string(file));
  }
  if (!j.is_object())
    return fail(ErrorCode::invalid_spec, "machine profile must be a JSON object",
                std::string(file));
  std::vector<Error> p;
  detail::unknown_keys(
      j, "",
      {"name", "max_rate_mm_per_min", "accel_mm_per_s2", "junction_deviation_mm",
       "arc_tolerance_mm", "planner_blocks", "travel_mm", "rx_buffer_bytes",
       "minimum_feed_mm_per_min", "minimum_junction_speed_mm_per_min", "description"},
      p, "is not a machine profile field");
  MachineProfile m;
  detail::read_string(j, "name", "", m.name, p);
  detail::read_axes(j, "max_rate_mm_per_min", "", m.max_rate_mm_per_min, p);
  detail::read_axes(j, "accel_mm_per_s2", "", m.accel_mm_per_s2, p);
  detail::read_axes(j, "travel_mm", "", m.travel_mm, p);
  detail::read_number(j, "junction_deviation_mm", "", m.junction_deviation_mm, p);
  detail::read_number(j, "arc_tolerance_mm", "", m.arc_tolerance_mm, p);
  detail::read_int(j, "planner_blocks", "", m.planner_blocks, p);
  detail::read_int(j, "rx_buffer_bytes", "", m.rx_buffer_bytes, p);
  detail::read_number(j, "minimum_feed_mm_per_min", "", m.minimum_feed_mm_per_min, p);
  detail::read_number(j, "minimum_junction_speed_mm_per_min", "",
                      m.minimum_junction_speed_mm_per_min, p);
  validate_into(p, m);
  if (!p.empty()) return profile_error(p, file);
  return m;
}

Result<MachineProfile> load_machine_profile(const std::filesystem::path& path) {
  auto text = read_whole_file(path, "machine profile");
  if (!text) return std::unexpected(text.error());
  return parse_machine_profile(*text, path.string());
}

std::string to_json(const MachineProfile& m) {
  json j;
  j["name"] = m.name;
  j["max_rate_mm_per_min"] = m.max_rate_mm_per_min;
  j["accel_mm_per_s2"] = m.accel_mm_per_s2;
  j["junction_deviation_mm"] = m.junction_deviation_mm;
  j["arc_tolerance_mm"] = m.arc_tolerance_mm;
  j["planner_blocks"] = m.planner_blocks;
  j["travel_mm"] = m.travel_mm;
  j["rx_buffer_bytes"] = m.rx_buffer_bytes;
  j["minimum_feed_mm_per_min"] = m.minimum_feed_mm_per_min;
  j["minimum_junction_speed_mm_per_min"] = m.minimum_junction_speed_mm_per_min;
  return j.dump(2) + "\n";
}

}  // namespace basso::cam
