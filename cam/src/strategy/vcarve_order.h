#pragma once
// Private: nearest-neighbour order of many V-carve sections in O(n log n)-ish time — the same
// greedy rule as linking.h's order_sections (next = the unvisited section whose start, or end
// when reversible, is nearest; reversed accordingly; closed loops are entered at their start),
// with the candidates in a uniform grid instead of a scan of all sections (the medial axis of a
// 5,000-segment outline has ~10,000 chains: the full scan was 65 % of the run time).

#include <vector>

#include "basso/cam/strategy/linking.h"

namespace basso::cam::detail {

void order_sections_by_grid(std::vector<Section>& sections, const Point3& start);

}  // namespace basso::cam::detail
