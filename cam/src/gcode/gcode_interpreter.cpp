#include "basso/cam/gcode/gcode_interpreter.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "basso/base/grbl_codes.h"
#include "basso/cam/arc_geometry.h"
#include "gcode/gcode_block.h"

// Checks and execution follow GRBL 1.1 gc_execute_line steps 3 and 4 (gcode.c) and the RS274/NGC
// order of execution (NIST RS274/NGC v3, 3.8): feed mode, F, S, T, M6, M3/M4/M5, coolant, G4,
// plane, units, G40/G49, coordinate system, path mode, distance mode, G28/G30/G92, motion, stop.

namespace basso::cam {
namespace {

using detail::AxisCommand;
using detail::Block;
using detail::LineError;
using detail::NonModal;
using detail::StopCommand;

constexpr double kMmPerInch = 25.4;

struct Executor {
  const ReaderOptions& options;
  int line;
  bool grbl;
  const ModalState& before;
  ModalState next;
  std::vector<Move> moves;
  std::array<bool, 26> used{};  // value words some command consumed

  std::unexpected<LineError> error(ErrorCode code, int number, std::string message,
                                   int column) const {
    return std::unexpected(
        detail::line_error(code, number, std::move(message), options, line, column));
  }
  std::expected<void, LineError> run(Block& b);
  std::expected<void, LineError> do_motion(Block& b, const Point3& target);
  void use(char c) { used[static_cast<std::size_t>(c - 'A')] = true; }
  std::expected<void, LineError> arc(Block& b, const Point3& target, Move& move);
};

double length_scale(bool inches) { return inches ? kMmPerInch : 1.0; }

std::expected<void, LineError> Executor::run(Block& b) {
  // Implicit motion: axis words without a command that takes them use the modal motion.
  if (b.any_axis() && b.axis_command == AxisCommand::none) b.axis_command = AxisCommand::motion;
  const MotionMode motion = b.motion.value_or(before.motion);
  if (b.present('N') && b.get('N') > 9999999)
    return error(ErrorCode::invalid_argument, grbl::invalid_line_number,
                 "line number N is over 9999999", b.col('N'));

  // Feed mode and feed.
  next.inverse_time = b.inverse_time.value_or(before.inverse_time);
  const bool inches = b.inches.value_or(before.inches);
  const double scale = length_scale(inches);
  if (next.inverse_time) {
    if (b.axis_command == AxisCommand::motion && motion != MotionMode::none &&
        motion != MotionMode::rapid && !b.present('F'))
      return error(ErrorCode::invalid_argument, grbl::undefined_feed_rate,
                   "inverse time mode (G93) needs an F word on every feed move", b.first_column);
    next.feed_mm_per_min = b.present('F') ? b.get('F') : 0.0;  // minutes^-1 in G93
    next.feed_set = b.present('F');
  } else if (b.present('F')) {
    next.feed_mm_per_min = b.get('F') * scale;
    next.feed_set = true;
  } else if (before.inverse_time) {
    next.feed_mm_per_min = 0.0;  // switching G93 -> G94 leaves the feed undefined
    next.feed_set = false;
  }
  if (b.present('S')) next.spindle_rpm = b.get('S');
  if (b.present('T')) next.selected_tool = static_cast<int>(std::lround(b.get('T')));

  if (b.non_modal == NonModal::dwell && !b.present('P'))
    return error(ErrorCode::invalid_argument, grbl::value_word_missing,
                 "G4 needs a P word (seconds)", b.non_modal_column);
  next.plane = b.plane.value_or(before.plane);
  next.inches = inches;
  next.absolute = b.absolute.value_or(before.absolute);
  next.arc_center_absolute = b.arc_center_absolute.value_or(before.arc_center_absolute);
  if (b.path_mode) next.path_mode = *b.path_mode;

  // Axis words -> mm.
  Point3 words{};
  for (int a = 0; a < 3; ++a)
    if (b.present(char('X' + a))) set_coordinate(words, a, b.get(char('X' + a)) * scale);
  auto has_axis = [&](int a) { return b.present(char('X' + a)); };

  // G43.1: exactly one Z word (GRBL gcode.c [14]).
  if (b.axis_command == AxisCommand::tool_length && b.tool_length_dynamic.value_or(false) &&
      (!has_axis(2) || has_axis(0) || has_axis(1)))
    return error(ErrorCode::invalid_argument, grbl::g43_dynamic_axis_error,
                 "G43.1 needs exactly a Z word", b.first_column);
  next.coord_system = b.coord_select.value_or(before.coord_system);
  const Point3 wcs = before.work_offsets[static_cast<std::size_t>(next.coord_system)];
  const double tlo = before.tool_length_offset_mm;
  auto offset = [&](int a) {
    return coordinate(wcs, a) + coordinate(before.g92_offset, a) + (a == 2 ? tlo : 0.0);
  };

  if (b.non_modal == NonModal::set_coordinates) {  // G10 L2 / L20 (GRBL gcode.c [19])
    if (!b.any_axis())
      return error(ErrorCode::invalid_argument, grbl::no_axis_words, "G10 needs axis words",
                   b.non_modal_column);
    if (!b.present('P') && !b.present('L'))
      return error(ErrorCode::invalid_argument, grbl::value_word_missing,
                   "G10 needs L2 or L20 and P", b.non_modal_column);
    const int p = static_cast<int>(std::trunc(b.get('P')));
    if (p > 6)
      return error(ErrorCode::invalid_argument, grbl::unsupported_coord_sys, "G10 P must be 0 to 6",
                   b.col('P'));
    const int l = static_cast<int>(std::trunc(b.get('L')));
    if ((l != 2 && l != 20) || (l == 2 && b.present('R')))
      return error(ErrorCode::unsupported, grbl::unsupported_command,
                   "G10 supports only L2 and L20 (without R)",
                   b.present('L') ? b.col('L') : b.non_modal_column);
    use('L');
    use('P');
    const std::size_t index =
        p > 0 ? static_cast<std::size_t>(p - 1) : static_cast<std::size_t>(next.coord_system);
    Point3 data = before.work_offsets[index];
    for (int a = 0; a < 3; ++a)
      if (has_axis(a))
        set_coordinate(data, a,
                       l == 20 ? coordinate(before.position, a) - coordinate(before.g92_offset, a) -
                                     coordinate(words, a) - (a == 2 ? tlo : 0.0)
                               : coordinate(words, a));
    next.work_offsets[index] = data;
  }
  if (b.non_modal == NonModal::machine_coords && motion != MotionMode::rapid &&
      motion != MotionMode::feed)
    return error(ErrorCode::invalid_argument, grbl::g53_invalid_motion_mode,
                 "G53 needs G0 or G1 motion", b.non_modal_column);
  if (b.non_modal == NonModal::set_offset && !b.any_axis())
    return error(ErrorCode::invalid_argument, grbl::no_axis_words, "G92 needs axis words",
                 b.non_modal_column);

  // Target of the axis words: distance mode, work and G92 offsets, tool length, G53 override.
  Point3 target = before.position;
  if (b.non_modal != NonModal::set_offset && b.non_modal != NonModal::set_coordinates &&
      b.axis_command != AxisCommand::tool_length)
    for (int a = 0; a < 3; ++a) {
      if (!has_axis(a)) continue;
      const double w = coordinate(words, a);
      double t;
      if (b.non_modal == NonModal::machine_coords)
        t = w;
      else if (next.absolute)
        t = w + offset(a);
      else
        t = coordinate(before.position, a) + w;
      set_coordinate(target, a, t);
    }
  if ((b.non_modal == NonModal::home28 || b.non_modal == NonModal::home30) && !b.any_axis())
    b.axis_command = AxisCommand::none;

  // Motion errors.
  if (motion == MotionMode::none) {
    if (b.any_axis() && b.axis_command != AxisCommand::non_modal)
      return error(ErrorCode::invalid_argument, grbl::axis_words_exist,
                   "axis words with G80 (motion cancelled) and no command that uses them",
                   b.first_column);
  }
  bool moving = motion != MotionMode::none && b.axis_command == AxisCommand::motion;
  if (moving && motion != MotionMode::rapid && next.feed_mm_per_min <= 0.0)
    return error(ErrorCode::invalid_argument, grbl::undefined_feed_rate,
                 std::string(motion == MotionMode::feed    ? "G1"
                             : motion == MotionMode::probe ? "G38"
                                                           : "G2/G3") +
                     " without a feed rate: give an F word",
                 b.motion_column ? b.motion_column : b.first_column);

  // G0/G1 without axis words only set the mode (GRBL: axis command none).
  if (moving && (motion == MotionMode::rapid || motion == MotionMode::feed) && !b.any_axis())
    moving = false;

  // Words used by something; the rest are unused (GRBL error 36).
  for (char c : {'N', 'F', 'S', 'T'}) use(c);
  if (b.axis_command != AxisCommand::none || b.non_modal == NonModal::set_offset)
    for (char c : {'X', 'Y', 'Z'}) use(c);
  if (b.axis_command == AxisCommand::tool_length)
    next.tool_length_offset_mm = b.tool_length_dynamic.value_or(false) ? coordinate(words, 2) : 0.0;
  if (b.non_modal == NonModal::dwell) use('P');
  if (!grbl && b.path_mode == PathMode::blending) {
    use('P');
    use('Q');
  }

  // Execute in the order of RS274/NGC.
  if (b.tool_change) {
    next.tool_number = next.selected_tool;
    ++next.tool_changes;
  }
  if (b.spindle) next.spindle = *b.spindle;
  if (b.coolant) next.coolant = *b.coolant;
  if (b.non_modal == NonModal::dwell) {
    Move m{MoveKind::dwell, before.position};
    m.dwell_s = b.get('P');
    m.source_line = line;
    moves.push_back(m);
  }
  switch (b.non_modal) {
    case NonModal::home28:
    case NonModal::home30: {
      if (b.axis_command != AxisCommand::none) {
        Move via{MoveKind::rapid, target};
        via.source_line = line;
        moves.push_back(via);
      }
      Move home{MoveKind::home,
                b.non_modal == NonModal::home28 ? before.g28_home : before.g30_home};
      home.source_line = line;
      moves.push_back(home);
      next.position = home.end;
      break;
    }
    case NonModal::set_home28:
      next.g28_home = before.position;
      break;
    case NonModal::set_home30:
      next.g30_home = before.position;
      break;
    case NonModal::set_offset:
      for (int a = 0; a < 3; ++a)
        if (has_axis(a))
          set_coordinate(next.g92_offset, a,
                         coordinate(before.position, a) - coordinate(wcs, a) -
                             coordinate(words, a) - (a == 2 ? tlo : 0.0));
      break;
    case NonModal::clear_offset:
      next.g92_offset = {};
      break;
    default:
      break;
  }
  next.motion = motion;
  if (moving) {
    if (auto r = do_motion(b, target); !r) return r;
  }
  for (int i = 0; i < 26; ++i)
    if (b.has[static_cast<std::size_t>(i)] && !used[static_cast<std::size_t>(i)])
      return error(
          ErrorCode::invalid_argument, grbl::unused_words,
          std::string("word '") + char('A' + i) + "' is not used by any command on this line",
          b.column[static_cast<std::size_t>(i)]);
  if (b.present('N')) next.line_number = static_cast<int>(b.get('N'));

  if (b.stop == StopCommand::pause || (b.stop == StopCommand::optional_pause && !grbl)) {
    Move m{MoveKind::pause, next.position};
    m.source_line = line;
    moves.push_back(m);
  } else if (b.stop == StopCommand::end) {
    // M2/M30 reset (RS274/NGC 3.6.1, GRBL 1.1): G1 G17 G90 G94 G54, G92 cleared, M5 M9.
    next.motion = MotionMode::feed;
    next.plane = Plane::xy;
    next.absolute = true;
    next.inverse_time = false;
    next.g92_offset = {};
    next.coord_system = 0;
    next.spindle = SpindleState::off;
    next.coolant = false;
    next.program_ended = true;
  }
  return {};
}

std::expected<void, LineError> Executor::do_motion(Block& b, const Point3& target) {
  const MotionMode mode = next.motion;
  Move m;
  m.end = target;
  m.source_line = line;
  if (mode == MotionMode::rapid) {
    m.kind = MoveKind::rapid;
  } else {
    m.feed_mm_per_min = next.feed_mm_per_min;
    if (mode == MotionMode::probe) {
      if (!b.any_axis())
        return error(ErrorCode::invalid_argument, grbl::no_axis_words,
                     "G38 probe without axis words",
                     b.motion_column ? b.motion_column : b.first_column);
      if (target == before.position)
        return error(ErrorCode::invalid_argument, grbl::invalid_target,
                     "G38 probe target is the current position",
                     b.motion_column ? b.motion_column : b.first_column);
      m.kind = MoveKind::feed;  // contact is not modelled: the probe runs to its target
    } else if (mode == MotionMode::feed) {
      m.kind = MoveKind::feed;
      if (next.inverse_time) {
        const double len = std::hypot(target.x - before.position.x, target.y - before.position.y,
                                      target.z - before.position.z);
        m.feed_mm_per_min = len * next.feed_mm_per_min;
      }
    } else {
      m.kind = mode == MotionMode::arc_cw ? MoveKind::arc_cw : MoveKind::arc_ccw;
      if (auto r = arc(b, target, m); !r) return r;
      if (next.inverse_time)
        m.feed_mm_per_min = arc_length(before.position, m) * next.feed_mm_per_min;
    }
  }
  if (m.kind != MoveKind::rapid && !(m.feed_mm_per_min > 0.0) && next.inverse_time) {
    // A zero-length move in G93 has no rate; keep it harmless.
    m.feed_mm_per_min = 1.0;
  }
  moves.push_back(m);
  next.position = target;
  return {};
}

std::expected<void, LineError> Executor::arc(Block& b, const Point3& target, Move& m) {
  const PlaneAxes ax = plane_axes(next.plane);
  const char axis_letter[3] = {'X', 'Y', 'Z'};
  const char offset_letter[3] = {'I', 'J', 'K'};
  const int column = b.motion_column ? b.motion_column : b.first_column;
  if (!b.any_axis())
    return error(ErrorCode::invalid_argument, grbl::no_axis_words, "arc without axis words",
                 column);
  if (!b.present(axis_letter[ax.u]) && !b.present(axis_letter[ax.v]))
    return error(ErrorCode::invalid_argument, grbl::no_axis_words_in_plane,
                 std::string("arc without an end point in its plane (") + axis_letter[ax.u] + "/" +
                     axis_letter[ax.v] + ")",
                 column);
  m.plane = next.plane;
  const Point3& start = before.position;
  const double su = coordinate(start, ax.u), sv = coordinate(start, ax.v);
  const double x = coordinate(target, ax.u) - su, y = coordinate(target, ax.v) - sv;
  const double scale = length_scale(next.inches);
  Point3 center = start;
  if (b.present('R')) {
    use('R');
    const bool same = grbl ? (start == target) : (x == 0.0 && y == 0.0);
    if (same)
      return error(ErrorCode::invalid_argument, grbl::invalid_target,
                   "R-format arc ends where it starts: a full circle needs I/J/K", b.col('R'));
    double r = b.get('R') * scale;
    const double d = std::hypot(x, y);
    double h2 = 4.0 * r * r - x * x - y * y;  // (2h)^2, GRBL gcode.c
    if (h2 < 0) {
      if (grbl || d / 2.0 - std::abs(r) > options.arc_r_tolerance_mm)
        return error(ErrorCode::invalid_argument, grbl::arc_radius_error,
                     "arc radius R" + std::to_string(std::abs(r)) +
                         " mm is too small to reach the end point (half the chord is " +
                         std::to_string(d / 2.0) + " mm)",
                     b.col('R'));
      h2 = 0.0;
    }
    double h_x2_div_d = -std::sqrt(h2) / d;
    if (m.kind == MoveKind::arc_ccw) h_x2_div_d = -h_x2_div_d;
    if (r < 0) h_x2_div_d = -h_x2_div_d;  // negative R: the arc of more than 180 degrees
    set_coordinate(center, ax.u, su + 0.5 * (x - y * h_x2_div_d));
    set_coordinate(center, ax.v, sv + 0.5 * (y + x * h_x2_div_d));
  } else {
    if (!b.present(offset_letter[ax.u]) && !b.present(offset_letter[ax.v]))
      return error(ErrorCode::invalid_argument, grbl::no_offsets_in_plane,
                   std::string("arc without a centre offset in its plane (") + offset_letter[ax.u] +
                       "/" + offset_letter[ax.v] + ") or R",
                   column);
    for (char c : {'I', 'J', 'K'}) use(c);
    if (!grbl && b.present(offset_letter[ax.linear]))
      return error(ErrorCode::invalid_argument, grbl::unused_words,
                   std::string("offset ") + offset_letter[ax.linear] + " is not in the arc's plane",
                   b.col(offset_letter[ax.linear]));
    for (int a : {ax.u, ax.v}) {
      const double off = b.present(offset_letter[a]) ? b.get(offset_letter[a]) * scale : 0.0;
      const double c = next.arc_center_absolute && !grbl ? off + coordinate(before.g92_offset, a)
                                                         : coordinate(start, a) + off;
      set_coordinate(center, a, c);
    }
    const double r0 = std::hypot(su - coordinate(center, ax.u), sv - coordinate(center, ax.v));
    const double r1 = std::hypot(coordinate(target, ax.u) - coordinate(center, ax.u),
                                 coordinate(target, ax.v) - coordinate(center, ax.v));
    const double delta = std::abs(r1 - r0);
    bool bad;
    if (grbl) {
      bad = delta > 0.005 && (delta > 0.5 || delta > 0.001 * r0);
    } else {
      bad = r0 < options.arc_r_tolerance_mm || r1 < options.arc_r_tolerance_mm ||
            delta > options.arc_radius_tolerance_mm ||
            delta / std::max(r0, r1) > options.arc_relative_tolerance;
    }
    if (bad)
      return error(ErrorCode::invalid_argument, grbl::invalid_target,
                   "arc end point does not lie on the arc: radius to start " + std::to_string(r0) +
                       " mm, to end " + std::to_string(r1) + " mm",
                   column);
  }
  m.center = center;
  m.turns = 1;
  if (!grbl && b.present('P')) {
    use('P');
    const double p = b.get('P');
    if (p < 1 || p != std::floor(p))
      return error(ErrorCode::invalid_argument, grbl::invalid_target,
                   "P on an arc is the number of turns, a whole number >= 1", b.col('P'));
    m.turns = static_cast<int>(p);
  }
  return {};
}

}  // namespace

GcodeInterpreter::GcodeInterpreter(ReaderOptions options) : options_(std::move(options)) {
  reset();
}

void GcodeInterpreter::reset(bool keep_position) {
  const Point3 position = keep_position ? state_.position : options_.start;
  state_ = ModalState{};
  state_.position = position;
  state_.g28_home = options_.home;
  state_.g30_home = options_.home;
  last_grbl_error_ = 0;
}

Result<std::vector<Move>> GcodeInterpreter::execute_line(std::string_view text, int line_number) {
  auto fail_with = [&](const LineError& e) -> Result<std::vector<Move>> {
    last_grbl_error_ = e.grbl;
    return std::unexpected(e.error);
  };
  auto lexed = detail::lex_line(text, line_number, options_);
  if (!lexed) return fail_with(lexed.error());
  last_grbl_error_ = 0;
  if (lexed->skipped || lexed->words.empty()) return std::vector<Move>{};
  auto block = detail::parse_block(lexed->words, line_number, options_);
  if (!block) return fail_with(block.error());
  Executor ex{options_, line_number, options_.dialect == GcodeDialect::grbl, state_, state_,
              {},       {}};
  if (auto r = ex.run(*block); !r) return fail_with(r.error());
  state_ = ex.next;
  return std::move(ex.moves);
}

}  // namespace basso::cam
