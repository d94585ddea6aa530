#include "gcode/gcode_block.h"

#include <cmath>
#include <string>

#include "basso/base/grbl_codes.h"

// Word classification follows GRBL 1.1 gc_execute_line step 2 (gcode.c) so that the grbl dialect
// fails on the same word with the same number; the linuxcnc dialect adds what LinuxCNC accepts and
// routers use (G90.1, G61.1, G64, M6, M7).

namespace basso::cam::detail {
namespace {

// Modal groups (NIST RS274/NGC v3 table 4), as bit numbers.
enum Group : int {
  g_non_modal,
  g_motion,
  g_plane,
  g_distance,
  g_arc_distance,
  g_feed_mode,
  g_units,
  g_cutter,
  g_tool_length,
  g_coord,
  g_path,
  m_stop,
  m_tool_change,
  m_spindle,
  m_coolant,
  group_count
};

const char* group_name(int g) {
  static const char* names[] = {"non-modal (G4 G28 G30 G53 G92)",
                                "motion (G0 G1 G2 G3 G80)",
                                "plane (G17 G18 G19)",
                                "distance (G90 G91)",
                                "arc distance (G90.1 G91.1)",
                                "feed mode (G93 G94)",
                                "units (G20 G21)",
                                "cutter compensation (G40)",
                                "tool length (G43.1 G49)",
                                "coordinate system (G54...)",
                                "path control (G61 G64)",
                                "stopping (M0 M1 M2 M30)",
                                "tool change (M6)",
                                "spindle (M3 M4 M5)",
                                "coolant (M7 M8 M9)"};
  return names[g];
}

std::string word_text(const Word& w) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%c%g", w.letter, w.value);
  return buf;
}

struct Parser {
  const ReaderOptions& options;
  int line;
  bool grbl;
  Block block;
  std::array<int, group_count> group_column{};

  std::unexpected<LineError> error(ErrorCode code, int number, std::string message,
                                   int column) const {
    return std::unexpected(line_error(code, number, std::move(message), options, line, column));
  }
  std::unexpected<LineError> unsupported(const Word& w, const std::string& why = {}) const {
    std::string m = "unsupported word " + word_text(w);
    if (!why.empty()) m += " (" + why + ")";
    return error(ErrorCode::unsupported, grbl::unsupported_command, std::move(m), w.column);
  }
  std::optional<LineError> take_group(int g, const Word& w) {
    if (group_column[static_cast<std::size_t>(g)] != 0)
      return line_error(ErrorCode::invalid_argument, grbl::modal_group_violation,
                        "two words of the " + std::string(group_name(g)) + " modal group (" +
                            word_text(w) + " and the word at column " +
                            std::to_string(group_column[static_cast<std::size_t>(g)]) + ")",
                        options, line, w.column);
    group_column[static_cast<std::size_t>(g)] = w.column;
    return std::nullopt;
  }
  std::optional<LineError> axis_command(AxisCommand kind, const Word& w) {
    if (block.axis_command != AxisCommand::none)
      return line_error(
          ErrorCode::invalid_argument, grbl::axis_command_conflict,
          "two commands that use axis words (" + word_text(w) + " and an earlier one)", options,
          line, w.column);
    block.axis_command = kind;
    return std::nullopt;
  }

  std::expected<void, LineError> g_word(const Word& w);
  std::expected<void, LineError> m_word(const Word& w);
  std::expected<void, LineError> value_word(const Word& w);
};

std::expected<void, LineError> Parser::g_word(const Word& w) {
  const int int_value = static_cast<int>(std::trunc(w.value));
  int mantissa = static_cast<int>(std::lround(100.0 * (w.value - int_value)));
  int group = -1;
  auto sub = [&](std::initializer_list<int> allowed) {  // accepts Gnn.m for the listed m*10
    for (int m : allowed)
      if (mantissa == m) {
        mantissa = 0;
        return true;
      }
    return false;
  };
  auto nonmodal = [&](NonModal nm, bool uses_axes) -> std::expected<void, LineError> {
    if (uses_axes)
      if (auto e = axis_command(AxisCommand::non_modal, w)) return std::unexpected(*e);
    block.non_modal = nm;
    block.non_modal_column = w.column;
    group = g_non_modal;
    return {};
  };
  std::expected<void, LineError> ok;
  if (w.value < 0) return unsupported(w);
  switch (int_value) {
    case 4:
      ok = nonmodal(NonModal::dwell, false);
      break;
    case 10:
      ok = nonmodal(NonModal::set_coordinates, true);
      break;
    case 28:
    case 30: {
      const bool set = mantissa == 10;
      if (!sub({0, 10})) return unsupported(w);
      const NonModal nm = int_value == 28 ? (set ? NonModal::set_home28 : NonModal::home28)
                                          : (set ? NonModal::set_home30 : NonModal::home30);
      ok = nonmodal(nm, !set);
      break;
    }
    case 53:
      ok = nonmodal(NonModal::machine_coords, false);
      break;
    case 92: {
      const bool clear = mantissa == 10;
      if (!sub({0, 10})) return unsupported(w);
      ok = nonmodal(clear ? NonModal::clear_offset : NonModal::set_offset, !clear);
      break;
    }
    case 38:
      // G38.2-G38.5 probe: a feed move to the target (contact is not modelled).
      if (auto e = axis_command(AxisCommand::motion, w)) return std::unexpected(*e);
      if (!sub({20, 30, 40, 50})) return unsupported(w);
      group = g_motion;
      block.motion = MotionMode::probe;
      block.motion_column = w.column;
      break;
    case 0:
    case 1:
    case 2:
    case 3:
      if (auto e = axis_command(AxisCommand::motion, w)) return std::unexpected(*e);
      [[fallthrough]];
    case 80:
      group = g_motion;
      block.motion = int_value == 0   ? MotionMode::rapid
                     : int_value == 1 ? MotionMode::feed
                     : int_value == 2 ? MotionMode::arc_cw
                     : int_value == 3 ? MotionMode::arc_ccw
                                      : MotionMode::none;
      block.motion_column = w.column;
      break;
    case 17:
    case 18:
    case 19:
      group = g_plane;
      block.plane = int_value == 17 ? Plane::xy : int_value == 18 ? Plane::xz : Plane::yz;
      break;
    case 90:
    case 91:
      if (mantissa == 0) {
        group = g_distance;
        block.absolute = int_value == 90;
      } else {
        group = g_arc_distance;
        if (mantissa != 10 || (grbl && int_value == 90))
          return unsupported(w, grbl ? "GRBL supports only G91.1" : "");
        mantissa = 0;
        block.arc_center_absolute = int_value == 90;
      }
      break;
    case 93:
    case 94:
      group = g_feed_mode;
      block.inverse_time = int_value == 93;
      break;
    case 20:
    case 21:
      group = g_units;
      block.inches = int_value == 20;
      break;
    case 40:
      group = g_cutter;
      break;
    case 43:
    case 49:
      if (auto e = axis_command(AxisCommand::tool_length, w)) return std::unexpected(*e);
      if (int_value == 43 && !sub({10}))
        return unsupported(w, "only G43.1 dynamic tool length offsets");
      group = g_tool_length;
      block.tool_length_dynamic = int_value == 43;
      break;
    case 54:
    case 55:
    case 56:
    case 57:
    case 58:
    case 59:
      if (!grbl && int_value != 54) return unsupported(w, "only G54 is supported");
      group = g_coord;
      block.coord_select = int_value - 54;
      break;
    case 61:
      group = g_path;
      if (mantissa == 10 && !grbl) {
        mantissa = 0;
        block.path_mode = PathMode::exact_stop;
      } else if (mantissa == 0) {
        block.path_mode = PathMode::exact_path;
      } else {
        return unsupported(w);
      }
      break;
    case 64:
      if (grbl) return unsupported(w, "GRBL supports only G61");
      group = g_path;
      block.path_mode = PathMode::blending;
      break;
    default:
      return unsupported(w);
  }
  if (!ok) return ok;
  if (mantissa > 0)
    return error(grbl ? ErrorCode::invalid_argument : ErrorCode::unsupported,
                 grbl::command_value_not_integer, "unsupported word " + word_text(w), w.column);
  if (auto e = take_group(group, w)) return std::unexpected(*e);
  return {};
}

std::expected<void, LineError> Parser::m_word(const Word& w) {
  const int int_value = static_cast<int>(std::trunc(w.value));
  const int mantissa = static_cast<int>(std::lround(100.0 * (w.value - int_value)));
  if (mantissa > 0)
    return error(grbl ? ErrorCode::invalid_argument : ErrorCode::unsupported,
                 grbl::command_value_not_integer, "unsupported word " + word_text(w), w.column);
  int group = -1;
  switch (w.value < 0 ? -1 : int_value) {
    case 0:
    case 1:
    case 2:
    case 30:
      group = m_stop;
      block.stop = int_value == 0   ? StopCommand::pause
                   : int_value == 1 ? StopCommand::optional_pause
                                    : StopCommand::end;
      break;
    case 3:
    case 4:
    case 5:
      group = m_spindle;
      block.spindle = int_value == 3   ? SpindleState::cw
                      : int_value == 4 ? SpindleState::ccw
                                       : SpindleState::off;
      break;
    case 6:
      if (grbl) return unsupported(w, "GRBL 1.1 has no tool change");
      group = m_tool_change;
      block.tool_change = true;
      break;
    case 7:
    case 8:
    case 9:
      if (grbl && int_value == 7) return unsupported(w, "GRBL 1.1 builds without M7 by default");
      group = m_coolant;
      block.coolant = int_value != 9;
      break;
    default:
      return unsupported(w);
  }
  if (auto e = take_group(group, w)) return std::unexpected(*e);
  return {};
}

std::expected<void, LineError> Parser::value_word(const Word& w) {
  switch (w.letter) {
    case 'F':
    case 'I':
    case 'J':
    case 'K':
    case 'L':
    case 'N':
    case 'P':
    case 'R':
    case 'S':
    case 'T':
    case 'X':
    case 'Y':
    case 'Z':
      break;
    case 'Q':
      if (grbl) return unsupported(w);
      break;
    case 'A':
    case 'B':
    case 'C':
      return unsupported(w, "rotary axes are not supported");
    case 'U':
    case 'V':
    case 'W':
      return unsupported(w, "only X, Y and Z axes are supported");
    case 'O':
      return unsupported(w, "subroutines are not supported");
    default:
      return unsupported(w);
  }
  if (w.letter == 'T' && grbl && w.value > 255)
    return error(ErrorCode::invalid_argument, grbl::max_value_exceeded,
                 "tool number " + word_text(w) + " is over GRBL's maximum of 255", w.column);
  const auto i = static_cast<std::size_t>(w.letter - 'A');
  if (block.has[i])
    return error(ErrorCode::invalid_argument, grbl::word_repeated,
                 std::string("word '") + w.letter + "' given twice (first at column " +
                     std::to_string(block.column[i]) + ")",
                 w.column);
  if ((w.letter == 'F' || w.letter == 'N' || w.letter == 'P' || w.letter == 'T' ||
       w.letter == 'S') &&
      w.value < 0)
    return error(ErrorCode::invalid_argument, grbl::negative_value,
                 std::string("word '") + w.letter + "' must not be negative", w.column);
  block.has[i] = true;
  block.value[i] = w.value;
  block.column[i] = w.column;
  return {};
}

}  // namespace

std::expected<Block, LineError> parse_block(const std::vector<Word>& words, int line_number,
                                            const ReaderOptions& options) {
  Parser p{options, line_number, options.dialect == GcodeDialect::grbl, {}, {}};
  if (!words.empty()) p.block.first_column = words.front().column;
  for (const Word& w : words) {
    std::expected<void, LineError> r;
    if (w.letter == 'G')
      r = p.g_word(w);
    else if (w.letter == 'M')
      r = p.m_word(w);
    else
      r = p.value_word(w);
    if (!r) return std::unexpected(r.error());
  }
  return p.block;
}

}  // namespace basso::cam::detail
