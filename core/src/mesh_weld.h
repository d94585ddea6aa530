#pragma once
// Private to basso_core: the two welds behind clean_mesh (mesh_clean.h), split over the current
// executor's workers (base/parallel.h). Each result is defined by the vertices' order alone, so it
// is the same for every thread count.
#include <cstdint>
#include <vector>

#include "basso/core/mesh.h"

namespace basso::mesh_detail {

// Exact weld: corners with bit-identical coordinates (-0 taken as +0) become one vertex.
// `unique` gets the distinct points in order of first occurrence; remap[i] = index of in[i] in it.
void weld_exact(const std::vector<Vec3f>& in, std::vector<Vec3f>& unique,
                std::vector<std::uint32_t>& remap);

// Tolerance weld: remap[i] = the smallest kept j < i with |v[i] − v[j]| <= tol (Euclidean),
// where j is kept when remap[j] = j; i itself when there is none. `box` bounds v; tol > 0.
void weld_tolerance(const std::vector<Vec3f>& v, const Box3& box, double tol,
                    std::vector<std::uint32_t>& remap);

}  // namespace basso::mesh_detail
