#pragma once
// Private to basso_cam: the passes of one raster direction, and the gouge check for their links.

#include <functional>
#include <vector>

#include "basso/cam/cl/cl_map.h"
#include "basso/cam/strategy/linking.h"
#include "basso/cam/strategy/milling.h"
#include "basso/core/heightfield.h"

namespace basso::cam::detail {

struct PassGroupOptions {
  int step_samples = 1;        // every k-th line (plus the last)
  double tolerance_mm = 0.01;  // simplification chord tolerance
  CutDirection cut = CutDirection::zigzag;
  int threads = 0;  // most workers, 0 = the current executor's (base/parallel.h)
  std::function<void(double)> progress;
  double progress_scale = 1.0, progress_offset = 0.0;  // reported = offset + scale * fraction
  bool along_y = false;        // passes along Y (one per selected column) instead of X
  bool limit_to_mask = false;  // cut only where the cutter reaches a sample inside the mask
  bool arcs = false;           // refit passes with arcs in the pass plane (pass_arcs.h)
  double arc_chord_allowance_mm = 0.002;  // PassArcOptions::chord_allowance_mm
  int arc_min_segments = 3;               // PassArcOptions::min_segments
  double corner_split_rad = 0.0;          // CornerSplitOptions::min_turn_rad (0 = off)
};

struct PassGroup {
  std::vector<Section> sections;  // one per pass (or per cut run of a pass), in line order
  LinkCheck link_check;           // exact check for links along the field's edge lines
};

// Indices 0, k, 2k, ... and n - 1.
std::vector<int> pass_lines(int n, int step);

Result<PassGroup> raster_pass_group(const Heightfield& field, const Tool& tool,
                                    const ClMapOptions& cl, const PassGroupOptions& options);

// CL along field column c (rows values), computed from a strip of the field around c.
Result<std::vector<float>> cl_column(const Heightfield& field, const Tool& tool,
                                     const ClMapOptions& cl, int c);

// The field with rows and columns swapped (mask too); origin swapped accordingly.
Heightfield transposed(const Heightfield& field);

}  // namespace basso::cam::detail
