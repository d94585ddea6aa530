// Mesh bounding box.
#include "basso/core/mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace basso {

double Box3::diagonal() const {
  double s = 0;
  for (int k = 0; k < 3; ++k) s += (double(max[k]) - min[k]) * (double(max[k]) - min[k]);
  return std::sqrt(s);
}

Box3 bounding_box(const Mesh& mesh) {
  if (mesh.triangles.empty()) return {};
  constexpr float inf = std::numeric_limits<float>::infinity();
  Box3 box{{inf, inf, inf}, {-inf, -inf, -inf}};
  for (const Triangle& t : mesh.triangles)
    for (std::uint32_t i : t)
      for (int k = 0; k < 3; ++k) {
        box.min[k] = std::min(box.min[k], mesh.vertices[i][k]);
        box.max[k] = std::max(box.max[k], mesh.vertices[i][k]);
      }
  return box;
}

}  // namespace basso
