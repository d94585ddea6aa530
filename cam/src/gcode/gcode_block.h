#pragma once
// Private: one G-code line's words sorted into commands and values (RS274/NGC modal groups),
// before any check that needs the modal state. Built by parse_block (gcode_block.cpp).

#include <array>
#include <optional>

#include "basso/cam/gcode/gcode_interpreter.h"
#include "gcode/gcode_lexer.h"

namespace basso::cam::detail {

enum class NonModal {
  none,
  dwell,
  home28,
  set_home28,
  home30,
  set_home30,
  machine_coords,
  set_offset,
  clear_offset,
  set_coordinates
};
enum class AxisCommand { none, non_modal, motion, tool_length };
enum class StopCommand { none, pause, optional_pause, end };

struct Block {
  std::optional<MotionMode> motion;
  NonModal non_modal = NonModal::none;
  AxisCommand axis_command = AxisCommand::none;
  std::optional<Plane> plane;
  std::optional<bool> inches, absolute, arc_center_absolute, inverse_time;
  std::optional<PathMode> path_mode;
  StopCommand stop = StopCommand::none;
  std::optional<SpindleState> spindle;
  bool tool_change = false;
  std::optional<int> coord_select;          // G54..G59 -> 0..5
  std::optional<bool> tool_length_dynamic;  // G43.1 (true) / G49 (false)
  std::optional<bool> coolant;
  int motion_column = 0, non_modal_column = 0, first_column = 1;

  // Value words 'A'..'Z': present, value, column.
  std::array<bool, 26> has{};
  std::array<double, 26> value{};
  std::array<int, 26> column{};
  bool present(char letter) const { return has[static_cast<std::size_t>(letter - 'A')]; }
  double get(char letter) const { return value[static_cast<std::size_t>(letter - 'A')]; }
  int col(char letter) const { return column[static_cast<std::size_t>(letter - 'A')]; }
  bool any_axis() const { return present('X') || present('Y') || present('Z'); }
};

std::expected<Block, LineError> parse_block(const std::vector<Word>& words, int line_number,
                                            const ReaderOptions& options);

}  // namespace basso::cam::detail
