#pragma once
// Private to basso_cam: corners of a raster pass that a GRBL-style planner takes fast.
//
// The planner's junction speed at a corner turning by theta is v^2 = a delta sin(h) / (1 - sin(h))
// with h = (pi - theta) / 2 (GRBL 1.1 planner.c, "junction deviation" delta, $11), about
// v = sqrt(8 a delta) / theta for small turns: at $11 = 0.01 mm, $120 = 10 mm/s^2, 0.9 mm/s /
// theta. Replacing the vertex V of a corner turning theta by two points T1, T2 on its segments, a
// short distance t from V, leaves two corners turning theta / 2 each, both taken twice as fast;
// between them the speed hardly changes (the chamfer is short), so the time lost at the corner
// halves.
//
// Exactness. T1 = V - t u1 and T2 = V + t u2 are put on the 0.1 um grid (x to nearest, z rounded
// up) and marked fine, so the writer emits them unchanged (Move::fine), and keep the pass a graph
// over x. The trimmed segments P -> T1 and T2 -> Q then lie at or above the verified segments P ->
// V and V -> Q over the same x (z linear between ends at or above them), and raising positions only
// raises the swept envelope, so they stay gouge-free. The chamfer T1 -> T2 itself is verified by
// PassCheck::clear and must stay at or below CL + tolerance at the samples it spans; one that fails
// is tried at half the distance, down to 2.5 um. A valley chamfer that still leaves the band is
// tried with V lowered by the excess (P -> V' and V' -> Q then verified by gouge_mm: the trimmed
// segments lie at or above them), a hill chamfer that gouges with V raised by the gouge (P -> V'
// and V' -> Q lie above the verified segments and are checked against the band's top); never two
// moved vertices in a row, so every trimmed segment lies at or above a verified one.

#include <span>
#include <vector>

#include "basso/core/heightfield.h"
#include "strategy/pass_arcs.h"

namespace basso::cam::detail {

struct CornerSplitOptions {
  // Corners between two straight segments turning more than this are split, rad. 0 = none; >= 0.
  double min_turn_rad = 0.0;
  double tolerance_mm = 0.01;  // band top: the chamfer stays at or below CL + tolerance
  double distance_mm = 0.02;   // t: how far from the vertex the chamfer starts, mm (> 0)
};

// `pass`: the fitted pass of one working-field row (x not decreasing), `cl` its CL at samples
// first .. first + cl.size() - 1. Returns the pass with its split corners; arcs and the corners at
// their ends are kept as they are, and so is every corner whose chamfer fails a check.
std::vector<PassVertex> split_pass_corners(std::span<const PassVertex> pass,
                                           std::span<const float> cl, int first,
                                           const Heightfield& work, const PassCheck& check,
                                           const CornerSplitOptions& options);

}  // namespace basso::cam::detail
