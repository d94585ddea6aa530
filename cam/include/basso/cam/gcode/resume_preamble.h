#pragma once
// Resuming a program at a chosen line: the lines before it are skipped, and a preamble brings the
// controller to the state GcodeInterpreter (gcode_interpreter.h) has at that line — the tool at
// the line's start point, and the same units, distance modes, plane, feed mode and feed, work
// offsets (G54..G59 and their G10 L2 / L20 values), G92 and tool length offsets, coordinate
// system, tool, spindle, coolant and motion mode. In this order:
//
//   G21 G90 G94 G17                  the preamble's own numbers are mm, absolute
//   [G92.1] [G49]                    when the program set G92 / G43.1 itself (they count from 0)
//   [G10 L2 P<k> ...]                work offsets the program set, to their values at the line
//   <frame> G0 Z<retract>            retract first: Z only, to max(safe Z, the line's start Z)
//   [T<n> M6]                        linuxcnc: the tool in the spindle at the line
//   M3|M4 S<rpm>, G4 P<dwell>        spindle as at the line, then its spin-up dwell
//   <frame> G0 X<x> Y<y>             above the start point
//   <frame> G1 Z<z> F<plunge>        plunge at the program's plunge feed (see below)
//   [G10 L20 P<k> ...] G5<k> [G92 ...] [G43.1 Z<tlo>]   offsets taken from the tool position
//   [G20] [G91] [G90.1] [G18|G19] [G93] [F<feed>] [M8] [G61.1|G64] [G0|G1|G80]   the line's modes
//
// <frame> is the frame the start point's axis lives in: the line's work coordinate system, another
// one, or machine coordinates (G53) after a G53 move. Safe Z is ResumeOptions::safe_z_mm in the
// line's work coordinates. The plunge feed is that of the last straight-down feed move before the
// line (else the first one after it, else default_plunge_feed_mm_per_min).
//
// What basso cannot know is never guessed (see cam/src/gcode/resume_frames.h): the controller's
// stored offsets and G28/G30 positions, the tool position before the first move, where a G38 probe
// stopped. A resume whose preamble would depend on one of them is refused with ErrorCode
// unsupported naming the line and the reason: e.g. the start point's axis last set by G28/G30 or
// a probe, a G92 or G10 L20 taken before any absolute move, G28.1/G30.1, G53 Z against work-frame
// safe Z, a modal G2/G3 the resume line continues, the spindle off below safe Z, a work offset
// the line needs that a G10 anywhere after it changes (the first run may have stored the new
// value). G92 and tool length offsets the program sets anywhere count from zero (GRBL clears both
// on reset): the preamble clears and re-sets them. Every preamble is checked before it is
// returned: executed by a fresh interpreter it reproduces the line's state.

#include <string>
#include <string_view>
#include <vector>

#include "basso/base/error.h"
#include "basso/cam/gcode/gcode_interpreter.h"

namespace basso::cam {

struct ResumeOptions {
  GcodeDialect dialect =
      GcodeDialect::grbl;        // the controller's rules (grbl: G54..G59; linuxcnc: G54, M6)
  double safe_z_mm = 5.0;        // retract height above work Z 0 at the resume line, mm, > 0
  double spindle_dwell_s = 2.0;  // spin-up dwell after M3/M4, s, >= 0 (0 = none)
  double default_plunge_feed_mm_per_min = 100.0;  // when the program has no plunge, mm/min, > 0
};

struct ResumePreamble {
  std::vector<std::string> lines;  // the preamble's blocks, in order (empty when from_line is 1)
  Point3 start;                    // the line's start point, interpreter machine mm
  double plunge_feed_mm_per_min = 0.0;  // feed of the preamble's plunge
};

// `from_line` is 1-based in `program`. invalid_argument: from_line outside the program or bad
// options; the interpreter's error for a skipped line that does not execute; unsupported for a
// resume the preamble cannot make safe.
Result<ResumePreamble> resume_preamble(std::string_view program, int from_line,
                                       const ResumeOptions& options = {});

}  // namespace basso::cam
