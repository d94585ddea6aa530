#pragma once
// GRBL 1.1 error and alarm code tables (grbl/doc/csv/error_codes_en_US.csv, alarm_codes_en_US.csv).
// In core because both the G-code reader's "GRBL check" mode (cam) and the GRBL streamer
// (protocol) speak these numbers.

#include <string_view>

namespace basso::grbl {

// Error numbers GRBL 1.1 answers as `error:N`.
enum ErrorNumber : int {
  expected_command_letter = 1,
  bad_number_format = 2,
  invalid_statement = 3,
  negative_value = 4,
  setting_disabled = 5,
  step_pulse_too_short = 6,
  eeprom_read_fail = 7,
  not_idle = 8,
  gcode_lock = 9,
  homing_not_enabled = 10,
  line_overflow = 11,
  step_rate_too_high = 12,
  check_door = 13,
  line_length_exceeded = 14,
  travel_exceeded = 15,
  invalid_jog_command = 16,
  laser_mode_needs_pwm = 17,
  unsupported_command = 20,
  modal_group_violation = 21,
  undefined_feed_rate = 22,
  command_value_not_integer = 23,
  axis_command_conflict = 24,
  word_repeated = 25,
  no_axis_words = 26,
  invalid_line_number = 27,
  value_word_missing = 28,
  unsupported_coord_sys = 29,
  g53_invalid_motion_mode = 30,
  axis_words_exist = 31,
  no_axis_words_in_plane = 32,
  invalid_target = 33,
  arc_radius_error = 34,
  no_offsets_in_plane = 35,
  unused_words = 36,
  g43_dynamic_axis_error = 37,
  max_value_exceeded = 38,
};

// GRBL's short description of `error:N`; "unknown error" for numbers it does not define.
std::string_view error_message(int number);
// GRBL's description of `ALARM:N`; "unknown alarm" for numbers it does not define.
std::string_view alarm_message(int number);

}  // namespace basso::grbl
