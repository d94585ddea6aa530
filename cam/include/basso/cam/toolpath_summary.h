#pragma once
// Totals of a toolpath for reports: moves, lengths and the feed-only time (each cutting move's
// length at its programmed feed; no acceleration, no rapids — see run_time_planner.h for that).

#include <cstddef>

#include "basso/cam/toolpath.h"

namespace basso::cam {

struct ToolpathSummary {
  std::size_t operations = 0;
  std::size_t moves = 0;
  std::size_t rapid_moves = 0;
  std::size_t cutting_moves = 0;  // feeds and arcs
  double rapid_length_mm = 0.0;
  double cutting_length_mm = 0.0;
  double feed_time_s = 0.0;  // sum of cutting length / feed, plus dwells
  std::size_t retracts = 0;  // rapids that climb to the toolpath's safe Z (from below it)
  Point3 min, max;           // bounding box of every end point (all zero when empty)
};

// Lengths start at the first move's end point (the start position is unknown); arcs count their
// helical length.
ToolpathSummary summarize(const Toolpath& toolpath);

}  // namespace basso::cam
