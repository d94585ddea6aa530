#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "basso/cam/strategy/waterline.h"
#include "strategy/waterline_repair.h"

namespace basso::cam {
namespace {

// The map with a one-sample ring of `outside` around it: value(i, j) for i in [0, rows + 2).
struct Ringed {
  const Heightfield& cl;
  double outside;
  int rows() const { return cl.rows + 2; }
  int cols() const { return cl.cols + 2; }
  double value(int i, int j) const {
    if (i < 1 || j < 1 || i > cl.rows || j > cl.cols) return outside;
    return cl.at(i - 1, j - 1);
  }
  double x(int j) const { return cl.origin_x_mm + (j - 1) * cl.pitch_mm; }
  double y(int i) const { return cl.origin_y_mm + (i - 1) * cl.pitch_mm; }
};

// Edge ids: horizontal (i,j)-(i,j+1) = 2 (i W + j); vertical (i,j)-(i+1,j) = 2 (i W + j) + 1.
std::int64_t h_edge(int i, int j, int w) { return 2 * (static_cast<std::int64_t>(i) * w + j); }
std::int64_t v_edge(int i, int j, int w) { return h_edge(i, j, w) + 1; }

// The point where the contour crosses edge `id`, and the edge's end on the low side (<= z).
detail::ContourVertex edge_point(const Ringed& g, std::int64_t id, double z) {
  const int w = g.cols();
  const std::int64_t cell = id / 2;
  const int i = static_cast<int>(cell / w), j = static_cast<int>(cell % w);
  const bool vertical = id % 2 == 1;
  const int i1 = vertical ? i + 1 : i, j1 = vertical ? j : j + 1;
  const double v0 = g.value(i, j), v1 = g.value(i1, j1);
  // Kept strictly inside the edge so loops touching at a sample exactly at z stay apart.
  const double t = std::clamp((z - v0) / (v1 - v0), 1e-7, 1.0 - 1e-7);
  const bool first_low = v0 <= z;
  return {{g.x(j) + t * (g.x(j1) - g.x(j)), g.y(i) + t * (g.y(i1) - g.y(i)), z},
          first_low ? g.x(j) : g.x(j1),
          first_low ? g.y(i) : g.y(i1)};
}

}  // namespace

namespace detail {

std::vector<VertexLoop> iso_contour_vertices(const Heightfield& cl, double z, double outside_mm) {
  const Ringed g{cl, outside_mm};
  const int w = g.cols();
  std::unordered_map<std::int64_t, std::int64_t> next;  // segment from-edge → to-edge
  std::vector<std::int64_t> starts;
  for (int i = 0; i + 1 < g.rows(); ++i) {
    for (int j = 0; j + 1 < w; ++j) {
      const double v[4] = {g.value(i, j), g.value(i, j + 1), g.value(i + 1, j + 1),
                           g.value(i + 1, j)};  // bl, br, tr, tl: counter-clockwise
      const bool in[4] = {v[0] > z, v[1] > z, v[2] > z, v[3] > z};
      if (in[0] == in[1] && in[1] == in[2] && in[2] == in[3]) continue;
      const std::int64_t edge[4] = {h_edge(i, j, w), v_edge(i, j + 1, w), h_edge(i + 1, j, w),
                                    v_edge(i, j, w)};  // bottom, right, top, left
      int cross[4], n = 0;
      for (int k = 0; k < 4; ++k)
        if (in[k] != in[(k + 1) % 4]) cross[n++] = k;
      // Each in→out crossing (in the counter-clockwise walk round the cell) joins the next
      // out→in crossing, or the previous one for a saddle whose centre is outside.
      const bool centre_in = (v[0] + v[1] + v[2] + v[3]) / 4.0 > z;
      for (int a = 0; a < n; ++a) {
        const int k = cross[a];
        if (!in[k]) continue;  // out→in: a segment's end
        const int b = (n == 4 && !centre_in) ? (a + n - 1) % n : (a + 1) % n;
        next[edge[k]] = edge[cross[b]];
        starts.push_back(edge[k]);
      }
    }
  }
  std::vector<VertexLoop> loops;
  for (std::int64_t s : starts) {
    auto it = next.find(s);
    if (it == next.end()) continue;  // already part of a loop
    VertexLoop loop;
    std::int64_t e = s;
    while (true) {
      auto cur = next.find(e);
      if (cur == next.end()) break;
      const detail::ContourVertex v = edge_point(g, e, z);
      if (loop.empty() || std::hypot(v.p.x - loop.back().p.x, v.p.y - loop.back().p.y) > 1e-12)
        loop.push_back(v);
      const std::int64_t to = cur->second;
      next.erase(cur);
      e = to;
      if (e == s) break;
    }
    if (loop.size() >= 3) {
      loop.push_back(loop.front());
      loops.push_back(std::move(loop));
    }
  }
  return loops;
}

}  // namespace detail

std::vector<ContourLoop> iso_contours(const Heightfield& cl, double z, double outside_mm) {
  std::vector<ContourLoop> loops;
  for (const auto& vertices : detail::iso_contour_vertices(cl, z, outside_mm)) {
    ContourLoop& loop = loops.emplace_back();
    loop.reserve(vertices.size());
    for (const auto& v : vertices) loop.push_back(v.p);
  }
  return loops;
}

}  // namespace basso::cam
