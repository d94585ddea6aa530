// Contour-parallel clearing of a waterline level: offset loops from a distance transform.
#include <algorithm>

#include "basso/cam/strategy/waterline.h"
#include "cl/cl_grid_check.h"
#include "strategy/distance_transform.h"
#include "strategy/waterline_repair.h"

namespace basso::cam {

namespace detail {

std::vector<std::vector<Point3>> offset_loop_candidates(const Heightfield& cl, int r0, int c0,
                                                        int rows, int cols, double z,
                                                        double stepover_mm) {
  std::vector<std::vector<Point3>> out;
  if (!(stepover_mm > cl.pitch_mm) || rows < 1 || cols < 1) return out;  // see the note below
  // Blocked: where the tool would cut below the CL, and everything off the relief.
  std::vector<unsigned char> blocked(cl.size(), 1);
  for (int r = std::max(0, r0); r < std::min(cl.rows, r0 + rows); ++r)
    for (int c = std::max(0, c0); c < std::min(cl.cols, c0 + cols); ++c)
      blocked[cl.index(r, c)] = cl.at(r, c) > z ? 1 : 0;
  const auto d = distance_transform(blocked, cl.rows, cl.cols);
  Heightfield dist(cl.rows, cl.cols, cl.pitch_mm);
  dist.origin_x_mm = cl.origin_x_mm, dist.origin_y_mm = cl.origin_y_mm;
  double far = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    dist.heights[i] = static_cast<float>(std::min(d[i], 1e9) * cl.pitch_mm);
    far = std::max(far, static_cast<double>(dist.heights[i]));
  }
  // The distance is 1-Lipschitz, so with a spacing above one pitch no loop vertex lies on an edge
  // that touches a blocked sample (the callers still check every loop).
  for (int k = 1; k * stepover_mm < far; ++k)
    for (auto& loop : iso_contours(dist, k * stepover_mm, -1.0)) {
      for (auto& p : loop) p.z = z;
      out.push_back(std::move(loop));
    }
  return out;
}

}  // namespace detail

std::vector<ContourLoop> clearing_loops(const Heightfield& cl, int r0, int c0, int rows, int cols,
                                        double z, double stepover_mm) {
  std::vector<ContourLoop> out;
  for (auto& loop : detail::offset_loop_candidates(cl, r0, c0, rows, cols, z, stepover_mm)) {
    bool clear = true;
    for (std::size_t i = 1; i < loop.size() && clear; ++i)
      clear = detail::segment_clear_of_cl(cl, loop[i - 1], loop[i], 1e-9);
    if (clear) out.push_back(std::move(loop));
  }
  return out;
}

}  // namespace basso::cam
