#include "basso/server/grid_data.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "basso/cam/arc_geometry.h"

namespace basso::server {

static_assert(std::endian::native == std::endian::little, "the 3D data formats are little-endian");

namespace {

template <class T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

// Distance from p to the segment a-b, mm.
double segment_distance(const PathVertex& p, const PathVertex& a, const PathVertex& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z;
  const double len2 = dx * dx + dy * dy + dz * dz;
  double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy + (p.z - a.z) * dz) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = a.x + t * dx - p.x, ey = a.y + t * dy - p.y, ez = a.z + t * dz - p.z;
  return std::sqrt(ex * ex + ey * ey + ez * ez);
}

// One greedy pass: extend each chord from the last kept vertex while every skipped vertex stays
// within tolerance (runs of at most 256 vertices, so a pass is linear).
std::vector<PathVertex> decimate_once(const std::vector<PathVertex>& path, double tolerance) {
  std::vector<PathVertex> out;
  if (path.empty()) return out;
  out.push_back(path.front());
  std::size_t anchor = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const bool last = i + 1 == path.size();
    bool keep = last || path[i].rapid != path[i + 1].rapid || i - anchor >= 256;
    if (!keep)
      for (std::size_t k = anchor + 1; k <= i && !keep; ++k)
        keep = segment_distance(path[k], path[anchor], path[i + 1]) > tolerance;
    if (keep) {
      out.push_back(path[i]);
      anchor = i;
    }
  }
  return out;
}

}  // namespace

GridData downsample(const Heightfield& f, int max_cells) {
  GridData g;
  if (f.empty()) return g;
  max_cells = std::max(max_cells, 2);
  const int step = std::max(
      1, static_cast<int>(std::ceil(std::max(f.rows, f.cols) / static_cast<double>(max_cells))));
  g.rows = (f.rows + step - 1) / step;
  g.cols = (f.cols + step - 1) / step;
  g.pitch_x_mm = g.pitch_y_mm = f.pitch_mm * step;
  // Each cell stands at the centre of its block of samples.
  g.origin_x_mm = f.origin_x_mm + f.pitch_mm * (std::min(step, f.cols) - 1) / 2.0;
  g.origin_y_mm = f.origin_y_mm + f.pitch_mm * (std::min(step, f.rows) - 1) / 2.0;
  g.z.assign(static_cast<std::size_t>(g.rows) * static_cast<std::size_t>(g.cols),
             std::numeric_limits<float>::quiet_NaN());
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (int gr = 0; gr < g.rows; ++gr)
    for (int gc = 0; gc < g.cols; ++gc) {
      double sum = 0;
      int n = 0;
      for (int r = gr * step; r < std::min(f.rows, (gr + 1) * step); ++r)
        for (int c = gc * step; c < std::min(f.cols, (gc + 1) * step); ++c)
          if (f.inside(r, c)) {
            sum += f.at(r, c);
            ++n;
          }
      if (n == 0) continue;
      const float z = static_cast<float>(sum / n);
      g.z[static_cast<std::size_t>(gr) * static_cast<std::size_t>(g.cols) +
          static_cast<std::size_t>(gc)] = z;
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
  if (lo <= hi) {
    g.z_min_mm = lo;
    g.z_max_mm = hi;
  }
  return g;
}

std::string encode_grid(const GridData& g) {
  std::string out = "BGRD";
  const bool has_nan = std::any_of(g.z.begin(), g.z.end(), [](float z) { return std::isnan(z); });
  put<std::uint32_t>(out, 1);
  put<std::uint32_t>(out, static_cast<std::uint32_t>(g.cols));
  put<std::uint32_t>(out, static_cast<std::uint32_t>(g.rows));
  for (double v : {g.origin_x_mm, g.origin_y_mm, g.pitch_x_mm, g.pitch_y_mm})
    put(out, static_cast<float>(v));
  put(out, g.z_min_mm);
  put(out, g.z_max_mm);
  put<std::uint32_t>(out, has_nan ? 1 : 0);
  put<std::uint32_t>(out, 0);
  out.append(reinterpret_cast<const char*>(g.z.data()), g.z.size() * sizeof(float));
  return out;
}

std::vector<PathVertex> toolpath_polyline(const cam::Toolpath& toolpath,
                                          double chord_tolerance_mm) {
  std::vector<PathVertex> out;
  cam::Point3 at{};
  bool started = false;
  auto add = [&](const cam::Point3& p, const cam::Move& m) {
    const bool rapid = m.kind == cam::MoveKind::rapid || m.kind == cam::MoveKind::home;
    out.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z),
                   static_cast<std::uint32_t>(std::max(m.source_line, 0)), rapid});
  };
  for (const auto& op : toolpath.operations)
    for (const auto& m : op.moves) {
      if (m.kind == cam::MoveKind::dwell || m.kind == cam::MoveKind::pause) continue;
      if (!started) {
        started = true;
        add(m.end, m);
      } else if (m.kind == cam::MoveKind::arc_cw || m.kind == cam::MoveKind::arc_ccw) {
        for (const auto& p : cam::arc_chords(at, m, chord_tolerance_mm)) add(p, m);
      } else {
        add(m.end, m);
      }
      at = m.end;
    }
  return out;
}

std::vector<PathVertex> decimate_polyline(const std::vector<PathVertex>& path, double tolerance_mm,
                                          std::size_t max_vertices) {
  std::vector<PathVertex> out = decimate_once(path, tolerance_mm);
  for (int i = 0; i < 16 && out.size() > max_vertices; ++i)
    out = decimate_once(path, tolerance_mm *= 2);
  if (out.size() > max_vertices && max_vertices >= 2) {
    const std::size_t stride = (out.size() + max_vertices - 2) / (max_vertices - 1);
    std::vector<PathVertex> thinned;
    for (std::size_t i = 0; i + 1 < out.size(); i += stride) thinned.push_back(out[i]);
    thinned.push_back(out.back());
    out = std::move(thinned);
  }
  return out;
}

std::string encode_toolpath(const std::vector<PathVertex>& path) {
  std::string out = "BTPH";
  put<std::uint32_t>(out, 1);
  put<std::uint32_t>(out, static_cast<std::uint32_t>(path.size()));
  put<std::uint32_t>(out, 0);
  for (const auto& v : path) {
    put(out, v.x);
    put(out, v.y);
    put(out, v.z);
    put<std::uint32_t>(out, (v.line & 0x7fffffffu) | (v.rapid ? 0x80000000u : 0u));
  }
  return out;
}

}  // namespace basso::server
