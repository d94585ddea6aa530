#pragma once
// G-code from the Toolpath IR — the only place that turns toolpaths into text.
//
// Dialects:
//  - grbl (GRBL 1.1): "G21 G90 G17 G94" header; "M3 S<rpm>" then "G4 P<s>" spin-up dwell; 3
//    decimals; only words GRBL accepts (no G64, G61.1, M6, canned cycles, arc P turns); every line
//    at most 79 characters plus '\n' (GRBL's 80-byte line buffer). A tool change between
//    operations is "M5", a comment naming the next tool, and "M0" (pause), then the spindle again.
//  - linuxcnc: the same plus "G64 P<tolerance>" (path blending) in the header, 4 decimals on
//    arcs (G0/G1 axis words have 3, 1 um, as on GRBL: the shortest numbers), and
//    "T<n> M6" in a multi-tool job, before the first operation and wherever the tool changes.
// Both: modal words (G0/G1, F, unchanged axes) are omitted when unchanged; the feed rate is given
// on the first move that needs it; numbers drop trailing zeros ("X12.5", "Z-0.25"); Z is rounded
// UP to the dialect's decimals so rounding never cuts deeper than the IR; the first move from the
// unknown start position, when it is a rapid, climbs to its Z first and then moves in XY. The
// program ends "M5" and "M30".

#include <string>
#include <string_view>

#include "basso/base/error.h"
#include "basso/cam/gcode/dialect.h"
#include "basso/cam/toolpath.h"

namespace basso::cam {

struct GcodeOptions {
  GcodeDialect dialect = GcodeDialect::grbl;
  double blend_tolerance_mm = 0.01;  // linuxcnc G64 P value, mm (> 0)
  double spindle_dwell_s = 2.0;      // G4 after M3, seconds (>= 0; 0 = no dwell)
  bool comments = false;             // "(op name)" comments; they cost serial bytes on GRBL
};

// The program text. Errors: invalid_argument for non-finite coordinates or a feed move without a
// positive feed; unsupported for moves the dialect cannot express (multi-turn arcs on GRBL).
Result<std::string> write_gcode(const Toolpath& toolpath, const GcodeOptions& options = {});

}  // namespace basso::cam
