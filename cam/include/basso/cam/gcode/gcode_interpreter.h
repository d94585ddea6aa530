#pragma once
// G-code interpreter: RS274/NGC text -> the Toolpath IR (toolpath.h), one line at a time.
//
// Two ways in:
//  - GcodeInterpreter: incremental. Feed it one line (a streamed line, as a controller receives
//    it) and get back the moves that line produces, in absolute machine mm, each tagged with its
//    source line. The simulated GRBL controller uses this with ReaderOptions::dialect = grbl.
//  - read_gcode / read_gcode_file: a whole program -> Toolpath, built on the interpreter. A new
//    Operation starts at every tool change (M6, or a GRBL "(tool change: T<n>)" comment + M0) and
//    at every spindle change.
//
// Supported subset (docs/simulation.md lists it): G0 G1 G2 G3 (I/J/K and R, helical, full circles,
// P turns), G4 P, G17 G18 G19, G20 G21, G90 G91, G90.1 G91.1, G93 G94, G40 G49 G80 (accepted),
// G54 (grbl: G55-G59), G10 L2/L20 (work offsets), G43.1/G49, G38.2-G38.5 (a feed move: probe
// contact is not modelled), G53, G92 G92.1, G61 G61.1 G64
// (recorded), G28 G30 (to ReaderOptions::home via an optional point), G28.1 G30.1,
// M0 M1 (pause), M2 M30 (end), M3 M4 M5 with S, M6 with T, M7 M8 M9 (accepted), F, N, comments
// "( )" and ";", "%" lines, block delete "/" (skip the line), whitespace and case anywhere.
//
// Errors: every failure is an Error with code parse_error (does not parse: bad number, letter
// without value), unsupported (a word basso understands but does not support), invalid_argument
// (a word that is fine on its own but wrong here: missing feed, two words of one modal group, arc
// radius that does not fit), or too_large (line over the dialect's limit) — always with line
// and column (1-based, column of the offending word) and file when known. A failed line changes
// nothing: the interpreter's state is exactly as before the line (as GRBL discards a bad line).
//
// GRBL check (dialect = grbl): the interpreter accepts exactly what GRBL 1.1's gc_execute_line
// accepts and rejects the rest; last_grbl_error() gives GRBL's error number (grbl_codes.h) for
// the last failed line. In the linuxcnc dialect last_grbl_error() is also set, to the number GRBL
// would most likely answer, so a caller can always report "error:N".

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "basso/base/error.h"
#include "basso/cam/gcode/dialect.h"
#include "basso/cam/toolpath.h"

namespace basso::cam {

struct ReaderOptions {
  GcodeDialect dialect = GcodeDialect::linuxcnc;  // which controller's rules to apply
  // Longest accepted line, characters. 0 = the dialect's limit (linuxcnc: 255 raw characters;
  // grbl: 79 characters after dropping whitespace and comments, GRBL's LINE_BUFFER_SIZE - 1).
  int max_line_length = 0;
  Point3 start{};  // tool position before the first line, mm (machine coordinates)
  Point3 home{};   // where G28 goes (GRBL's stored G28 position; default machine zero), mm
  bool block_delete = true;  // linuxcnc: a line starting with "/" is skipped (GRBL ignores the "/")
  // Arc end point checks (linuxcnc dialect; LinuxCNC interp_arc.cc, interp_internal.hh): a centre
  // format arc fails when its start and end radii differ by more than arc_radius_tolerance_mm OR
  // by more than arc_relative_tolerance of the larger radius; an R format arc fails when half the
  // chord exceeds |R| by more than arc_r_tolerance_mm. The grbl dialect uses GRBL's own rules
  // instead (fail when the difference is > 0.5 mm, or > 0.005 mm and > 0.1 % of the radius).
  double arc_radius_tolerance_mm = 0.0283;  // mm, >= 0: LinuxCNC CENTER_ARC_RADIUS_TOLERANCE_MM
  double arc_relative_tolerance = 0.001;    // >= 0: LinuxCNC SPIRAL_RELATIVE_TOLERANCE
  double arc_r_tolerance_mm = 0.00127;      // mm, >= 0: LinuxCNC RADIUS_TOLERANCE_MM
  std::string file;                         // file name for error messages ("" = none)
};

enum class MotionMode { rapid, feed, arc_cw, arc_ccw, none, probe };  // G0 G1 G2 G3 G80 G38.x
enum class SpindleState { off, cw, ccw };                             // M5 M3 M4
enum class PathMode { exact_path, exact_stop, blending };             // G61 G61.1 G64

// The modal state after the lines executed so far. Positions are absolute mm.
struct ModalState {
  MotionMode motion = MotionMode::rapid;  // GRBL and LinuxCNC start in G0 (GRBL) / G80-like
  Plane plane = Plane::xy;
  bool inches = false;               // G20 (true) / G21
  bool absolute = true;              // G90 / G91
  bool arc_center_absolute = false;  // G90.1 / G91.1 (default incremental I/J/K)
  double feed_mm_per_min = 0.0;      // last F, in mm/min (converted when G20)
  bool feed_set = false;             // an F word has been seen
  double spindle_rpm = 0.0;          // last S
  SpindleState spindle = SpindleState::off;
  int tool_number = 0;    // tool in the spindle (after M6); 0 = none yet
  int selected_tool = 0;  // last T word (becomes tool_number on M6)
  int tool_changes = 0;   // number of M6 executed
  PathMode path_mode = PathMode::exact_path;
  bool coolant = false;       // M7/M8 on, M9 off
  Point3 position{};          // current tool position, mm (machine = program + g92_offset)
  Point3 g92_offset{};        // G92 offset, mm (G92.1 and M2/M30 clear it)
  Point3 g28_home{};          // where G28 goes (ReaderOptions::home; G28.1 stores)
  Point3 g30_home{};          // where G30 goes (ReaderOptions::home; G30.1 stores)
  bool inverse_time = false;  // G93 (true) / G94
  int coord_system = 0;       // G54..G59 -> 0..5
  std::array<Point3, 6> work_offsets{};  // G54..G59 offsets, mm (set by G10 L2/L20; else zero)
  double tool_length_offset_mm = 0.0;    // G43.1 Z offset (G49 clears)
  int line_number = 0;                   // last N word, 0 = none
  bool program_ended = false;            // M2/M30 seen (further motion lines are still accepted)
};

class GcodeInterpreter {
 public:
  explicit GcodeInterpreter(ReaderOptions options = {});

  // Interprets one line (without its newline; a trailing '\r' is dropped). `line_number` is
  // 1-based and goes into Move::source_line and any Error. Returns the moves the line produces
  // (often none: modal-only lines; several for G28 with an intermediate point). On failure the
  // state is unchanged and last_grbl_error() tells GRBL's error number.
  Result<std::vector<Move>> execute_line(std::string_view line, int line_number);

  const ModalState& state() const { return state_; }
  const ReaderOptions& options() const { return options_; }
  // GRBL error number (grbl::ErrorNumber) of the last failed execute_line; 0 after a success.
  int last_grbl_error() const { return last_grbl_error_; }
  // Back to the power-on state (position = options.start), as GRBL's soft reset keeps position:
  // pass keep_position = true for that.
  void reset(bool keep_position = false);

 private:
  ReaderOptions options_;
  ModalState state_;
  int last_grbl_error_ = 0;
};

// A whole program -> Toolpath. Operations: one per tool / spindle setting, named "T<n>" or
// "program"; Operation::tool is a default Tool named "T<n>" (G-code carries no geometry).
// Tool changes: M6 (the T word's tool), and basso's manual change for GRBL, which has no M6 — a
// comment "(tool change: T<n> NAME)" (gcode_writer.cpp; case and spaces free, on the M0's line
// or before it) followed by M0: the M0 ends the operation and the moves after it are tool n's.
// A plain M0, or one after a motion move that followed the comment, changes nothing. Moves
// before any change are tool 1's.
// Toolpath::safe_z_mm is the highest rapid Z seen (5 mm when there is none).
Result<Toolpath> read_gcode(std::string_view text, const ReaderOptions& options = {});
// Reads the file; errors carry the path. Files over 512 MiB are refused (too_large).
Result<Toolpath> read_gcode_file(const std::filesystem::path& path, ReaderOptions options = {});

}  // namespace basso::cam
