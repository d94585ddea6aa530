#pragma once
// Private: which coordinate frame each number of the interpreter's state lives in, for the
// resume preamble (resume_preamble.cpp).
//
// GcodeInterpreter takes everything it cannot know as zero: the controller's stored work offsets
// (G54..G59), the operator's G92 and tool length offsets, the stored G28/G30 positions, where the
// tool was before the first move and where a probe stopped. The real value of each number in its
// state is therefore `interpreted + Σ c_i · U_i`, a sum over those unknowns U_i with integer
// coefficients. An Anchor holds the coefficients. Two numbers with the same Anchor differ by a
// known amount on every machine; a preamble is safe exactly when every number of its final state
// has the Anchor (and the interpreted value) the program had at the resume line.

#include <array>

#include "basso/cam/gcode/gcode_interpreter.h"
#include "gcode/gcode_block.h"

namespace basso::cam::detail {

enum Unknown : int {
  start_position,                      // the tool before the program's first move
  probe_contact,                       // where a G38 probe stopped
  operator_offset,                     // + k (0..5): the controller's stored G54+k offset
  operator_g92 = operator_offset + 6,  // the controller's G92 offset at program start
  operator_tlo,                        // the controller's tool length offset at program start (Z)
  stored_g28,                          // the controller's stored G28 position
  stored_g30,                          // the controller's stored G30 position
  resume_position,                     // the tool when the preamble starts
  stale_offset,                  // + k: G54+k at resume time, after the program had changed it
  stale_g92 = stale_offset + 6,  // G92 at resume time, after the program had changed it
  stale_tlo,  // tool length offset at resume time, after the program had changed it
  unknown_count
};

struct Anchor {
  std::array<int, unknown_count> c{};
  friend Anchor operator+(Anchor a, const Anchor& b) {
    for (int i = 0; i < unknown_count; ++i) a.c[i] += b.c[i];
    return a;
  }
  friend Anchor operator-(Anchor a, const Anchor& b) {
    for (int i = 0; i < unknown_count; ++i) a.c[i] -= b.c[i];
    return a;
  }
  friend bool operator==(const Anchor&, const Anchor&) = default;
  static Anchor of(int unknown) {
    Anchor a;
    a.c[static_cast<std::size_t>(unknown)] = 1;
    return a;
  }
  bool uses(int unknown) const { return c[static_cast<std::size_t>(unknown)] != 0; }
};

using Axes = std::array<Anchor, 3>;  // X Y Z

struct Frames {
  Axes position;                       // the tool
  std::array<Axes, 6> work;            // G54..G59
  Axes g92;                            // G92 offset
  Anchor tlo;                          // tool length offset (Z)
  Axes g28, g30;                       // stored home positions
  std::array<int, 3> position_line{};  // program line that last moved each axis (0 = none)
  std::array<std::array<int, 3>, 6> work_line{};  // line of the G10 that set it (0 = never)
  int g92_line = 0, tlo_line = 0, home_line = 0;  // line that last set them (0 = never)
};

// The frames at the first line of a program. A program that sets G92 (or G43.1/G49) itself
// counts it from zero: GRBL clears both on every reset, so they are no part of a machine's setup.
Frames program_start_frames(bool program_sets_g92, bool program_sets_tlo);

// The frames of a controller about to run a resume preamble: the tool anywhere, the offsets the
// program changes anywhere (`changed_work`, G92, tool length) stale — the first run may have
// changed them — and the rest as at program start.
Frames resume_start_frames(const std::array<std::array<int, 3>, 6>& changed_work,
                           bool program_sets_g92, bool program_sets_tlo);

// Follows one executed line; `after` is the interpreter's state after it.
void follow_line(Frames& frames, Block block, const ModalState& after, int line);

}  // namespace basso::cam::detail
