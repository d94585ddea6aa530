#include "resume_frames.h"

// Mirrors the offset arithmetic of GcodeInterpreter (gcode_interpreter.cpp, Executor::run) on
// Anchors instead of numbers; keep the two in step.

namespace basso::cam::detail {
namespace {

Axes all(Anchor a) { return {a, a, a}; }

}  // namespace

Frames program_start_frames(bool program_sets_g92, bool program_sets_tlo) {
  Frames f;
  f.position = all(Anchor::of(start_position));
  for (int k = 0; k < 6; ++k)
    f.work[static_cast<std::size_t>(k)] = all(Anchor::of(operator_offset + k));
  if (!program_sets_g92) f.g92 = all(Anchor::of(operator_g92));
  if (!program_sets_tlo) f.tlo = Anchor::of(operator_tlo);
  f.g28 = all(Anchor::of(stored_g28));
  f.g30 = all(Anchor::of(stored_g30));
  return f;
}

Frames resume_start_frames(const std::array<std::array<int, 3>, 6>& changed_work,
                           bool program_sets_g92, bool program_sets_tlo) {
  Frames f = program_start_frames(program_sets_g92, program_sets_tlo);
  f.position = all(Anchor::of(resume_position));
  for (std::size_t k = 0; k < 6; ++k)
    for (std::size_t a = 0; a < 3; ++a)
      if (changed_work[k][a] != 0) f.work[k][a] = Anchor::of(stale_offset + static_cast<int>(k));
  if (program_sets_g92) f.g92 = all(Anchor::of(stale_g92));
  if (program_sets_tlo) f.tlo = Anchor::of(stale_tlo);
  return f;
}

void follow_line(Frames& f, Block b, const ModalState& after, int line) {
  if (b.any_axis() && b.axis_command == AxisCommand::none) b.axis_command = AxisCommand::motion;
  const MotionMode motion = after.motion;
  const auto k = static_cast<std::size_t>(after.coord_system);
  auto has = [&](std::size_t a) { return b.present(static_cast<char>('X' + a)); };
  auto tlo_of = [&](std::size_t a) { return a == 2 ? f.tlo : Anchor{}; };
  const Frames was = f;  // every right-hand side reads the state before the line

  if (b.non_modal == NonModal::set_coordinates) {  // G10 L2 / L20
    const int p = static_cast<int>(b.get('P'));
    const std::size_t index = p > 0 ? static_cast<std::size_t>(p - 1) : k;
    const bool relative = static_cast<int>(b.get('L')) == 20;
    for (std::size_t a = 0; a < 3; ++a)
      if (has(a)) {
        f.work[index][a] = relative ? was.position[a] - was.g92[a] - tlo_of(a) : Anchor{};
        f.work_line[index][a] = line;
      }
  }
  const bool sets_offsets =
      b.non_modal == NonModal::set_offset || b.non_modal == NonModal::set_coordinates;
  Axes target = was.position;
  if (!sets_offsets && b.axis_command != AxisCommand::tool_length)
    for (std::size_t a = 0; a < 3; ++a) {
      if (!has(a)) continue;
      if (b.non_modal == NonModal::machine_coords)
        target[a] = Anchor{};
      else if (after.absolute)
        target[a] = was.work[k][a] + was.g92[a] + tlo_of(a);
    }
  if (b.axis_command == AxisCommand::tool_length) {
    f.tlo = Anchor{};
    f.tlo_line = line;
  }
  switch (b.non_modal) {
    case NonModal::home28:
    case NonModal::home30:
      f.position = b.non_modal == NonModal::home28 ? was.g28 : was.g30;
      f.position_line = {line, line, line};
      break;
    case NonModal::set_home28:
    case NonModal::set_home30:
      (b.non_modal == NonModal::set_home28 ? f.g28 : f.g30) = was.position;
      f.home_line = line;
      break;
    case NonModal::set_offset:
      for (std::size_t a = 0; a < 3; ++a)
        if (has(a)) f.g92[a] = was.position[a] - was.work[k][a] - tlo_of(a);
      f.g92_line = line;
      break;
    case NonModal::clear_offset:
      f.g92 = {};
      f.g92_line = line;
      break;
    default:
      break;
  }
  const bool moving =
      motion != MotionMode::none && b.axis_command == AxisCommand::motion && b.any_axis();
  if (moving)
    for (std::size_t a = 0; a < 3; ++a)
      if (has(a)) {
        f.position[a] = motion == MotionMode::probe ? Anchor::of(probe_contact) : target[a];
        f.position_line[a] = line;
      }
  if (b.stop == StopCommand::end) {  // M2/M30 clear G92 (the interpreter's reset)
    f.g92 = {};
    f.g92_line = line;
  }
}

}  // namespace basso::cam::detail
