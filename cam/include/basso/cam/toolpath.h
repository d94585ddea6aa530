#pragma once
// The toolpath IR: what strategies produce, what the G-code writer turns into text and what the
// G-code reader turns text back into — in the spirit of LinuxCNC's canonical machining commands.
// Always absolute coordinates in mm, feeds in mm/min, whatever the G-code said (G20/G91 are
// resolved by the reader).

#include <string>
#include <vector>

#include "basso/cam/tool.h"

namespace basso::cam {

struct Point3 {
  double x = 0.0, y = 0.0, z = 0.0;
  friend bool operator==(const Point3&, const Point3&) = default;
};

enum class MoveKind {
  rapid,    // G0 to `end`
  feed,     // G1 to `end` at feed_mm_per_min
  arc_cw,   // G2 to `end` around `center` in `plane` (helical when the third axis changes)
  arc_ccw,  // G3
  dwell,    // G4 for dwell_s seconds (end = current position)
  pause,    // M0/M1 program pause (end = current position)
  home,     // G28: rapid to `end` (the machine home as the reader knows it)
};

enum class Plane { xy, xz, yz };  // G17, G18, G19

struct Move {
  MoveKind kind = MoveKind::feed;
  Point3 end;                    // position after the move
  Point3 center;                 // arcs: absolute centre (its plane coordinates are used)
  Plane plane = Plane::xy;       // arcs
  int turns = 1;                 // arcs: full turns (G2 ... P n), 1 = the ordinary arc
  double feed_mm_per_min = 0.0;  // feed, arcs
  double dwell_s = 0.0;          // dwell
  int source_line = 0;           // line in the G-code it was read from (0 = generated)
  // G0/G1: the axis words at 0.1 um instead of the writer's 1 um (short segments whose direction
  // the planner reads from the text: split pass corners). Default false.
  bool fine = false;

  friend bool operator==(const Move&, const Move&) = default;
};

// One operation: one tool, one spindle setting, a list of moves — a section of the program.
struct Operation {
  std::string name;  // "rough", "finish raster-x", ...
  Tool tool;
  int tool_number = 1;            // T word for dialects that change tools
  double spindle_rpm = 0.0;       // 0 = spindle off
  bool spindle_clockwise = true;  // M3 (true) or M4
  std::vector<Move> moves;

  friend bool operator==(const Operation&, const Operation&) = default;
};

struct Toolpath {
  std::vector<Operation> operations;
  double safe_z_mm = 5.0;  // clearance height above the stock top used for retracts

  std::size_t move_count() const {
    std::size_t n = 0;
    for (const auto& op : operations) n += op.moves.size();
    return n;
  }
  friend bool operator==(const Toolpath&, const Toolpath&) = default;
};

}  // namespace basso::cam
