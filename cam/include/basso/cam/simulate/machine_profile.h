#pragma once
// A machine's motion limits, in GRBL's terms (settings $11, $12, $110-$112, $120-$122,
// $130-$132). Loaded from config/machines/<name>.json and validated: every problem is listed in
// one Error (code invalid_spec, field = the first bad field, message lists all of them).
//
// JSON (every field optional, missing ones take the defaults below, unknown fields are errors):
//   { "name": "hobby-router",
//     "max_rate_mm_per_min": [x, y, z],  "accel_mm_per_s2": [x, y, z],
//     "junction_deviation_mm": 0.01, "arc_tolerance_mm": 0.002, "planner_blocks": 15,
//     "travel_mm": [x, y, z], "rx_buffer_bytes": 128, "minimum_feed_mm_per_min": 1.0,
//     "minimum_junction_speed_mm_per_min": 0.0, "description": "free text" }

#include <array>
#include <filesystem>
#include <string>
#include <string_view>

#include "basso/base/error.h"

namespace basso::cam {

struct MachineProfile {
  std::string name = "grbl-defaults";
  // Per-axis maximum rate, mm/min (GRBL $110, $111, $112); > 0. Rapids run at this, limited
  // along the move direction. GRBL defaults: 500 mm/min.
  std::array<double, 3> max_rate_mm_per_min{500.0, 500.0, 500.0};
  // Per-axis acceleration, mm/s^2 (GRBL $120, $121, $122); > 0. GRBL defaults: 10 mm/s^2.
  std::array<double, 3> accel_mm_per_s2{10.0, 10.0, 10.0};
  double junction_deviation_mm = 0.01;  // GRBL $11, mm, > 0 (0.01 default)
  double arc_tolerance_mm = 0.002;      // GRBL $12, mm, > 0: chord error when splitting arcs
  int planner_blocks = 15;              // look-ahead blocks (GRBL BLOCK_BUFFER_SIZE - 1), 1..1000
  // Machine travel per axis, mm (GRBL $130-$132); > 0. GRBL's soft limits take machine space as
  // [-travel, 0] per axis after homing; the dry run checks program coordinates against a box of
  // this size placed where DryRunOptions says (dry_run.h).
  std::array<double, 3> travel_mm{200.0, 200.0, 200.0};
  int rx_buffer_bytes = 128;             // controller serial receive buffer (GRBL: 128), >= 16
  double minimum_feed_mm_per_min = 1.0;  // GRBL MINIMUM_FEED_RATE, mm/min, > 0
  double minimum_junction_speed_mm_per_min = 0.0;  // GRBL MINIMUM_JUNCTION_SPEED, >= 0

  friend bool operator==(const MachineProfile&, const MachineProfile&) = default;
};

// Checks every field; the error lists all problems ("accel_mm_per_s2[2] must be > 0; ...").
Result<MachineProfile> validate(MachineProfile profile);

// Parses a JSON text (file is only used in error messages).
Result<MachineProfile> parse_machine_profile(std::string_view json_text,
                                             std::string_view file = {});
// Reads and validates config/machines/<name>.json (or any path).
Result<MachineProfile> load_machine_profile(const std::filesystem::path& path);

// The profile as JSON text (pretty-printed), the same format load_machine_profile reads.
std::string to_json(const MachineProfile& profile);

}  // namespace basso::cam
