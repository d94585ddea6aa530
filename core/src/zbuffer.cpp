// Orthographic scanline z-buffer (zbuffer.h) and view frames.
#include "basso/core/zbuffer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "parallel_rows.h"

namespace basso {
namespace {

Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3d& a) { return std::sqrt(dot(a, a)); }
Vec3d scaled(const Vec3d& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }

std::unexpected<Error> bad(const char* field, std::string message) {
  Error e{ErrorCode::invalid_argument, std::move(message)};
  e.field = field;
  return std::unexpected(e);
}

struct Projected {
  double u, v, h;  // u, v in sample units from the grid origin; h model units
};

}  // namespace

Result<ViewFrame> make_view_frame(Vec3d toward, std::optional<Vec3d> up) {
  const double n = norm(toward);
  if (!std::isfinite(n) || n == 0)
    return bad("view", "the view direction must be a finite, non-zero vector");
  toward = scaled(toward, 1 / n);
  Vec3d u = up.value_or(std::abs(toward[2]) >= std::sqrt(0.5) ? Vec3d{0, 1, 0} : Vec3d{0, 0, 1});
  const double un = norm(u);
  if (!std::isfinite(un) || un == 0)
    return bad("up", "the up direction must be a finite, non-zero vector");
  u = scaled(u, 1 / un);
  Vec3d w = {u[0] - dot(u, toward) * toward[0], u[1] - dot(u, toward) * toward[1],
             u[2] - dot(u, toward) * toward[2]};
  const double wn = norm(w);
  if (wn < 1e-6) return bad("up", "the up direction is parallel to the view direction");
  ViewFrame f;
  f.toward = toward;
  f.up = scaled(w, 1 / wn);
  f.right = cross(f.up, f.toward);
  return f;
}

Result<Vec3d> parse_view_direction(std::string_view text, const char* field) {
  std::string_view t = text;
  double sign = 1;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    sign = t[0] == '-' ? -1 : 1;
    t.remove_prefix(1);
  }
  if (t == "x" || t == "X") return Vec3d{sign, 0, 0};
  if (t == "y" || t == "Y") return Vec3d{0, sign, 0};
  if (t == "z" || t == "Z") return Vec3d{0, 0, sign};
  const auto comma = text.find(',');
  double az = 0, el = 0;
  auto number = [](std::string_view s, double& out) {
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && p == s.data() + s.size() && std::isfinite(out);
  };
  if (comma == std::string_view::npos || !number(text.substr(0, comma), az) ||
      !number(text.substr(comma + 1), el))
    return bad(field, "'" + std::string(text) +
                          "' is not a direction: give +x, -x, +y, -y, +z, -z or AZ,EL in degrees");
  if (el < -90 || el > 90) return bad(field, "elevation must be in [-90, 90] degrees");
  const double a = az * std::numbers::pi / 180, e = el * std::numbers::pi / 180;
  return Vec3d{std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
}

std::size_t DepthBuffer::covered() const {
  return static_cast<std::size_t>(
      std::count_if(triangle.begin(), triangle.end(), [](std::int32_t t) { return t >= 0; }));
}

ViewExtent view_extent(const std::vector<Vec3f>& vertices, const ViewFrame& frame) {
  ViewExtent e;
  if (vertices.empty()) return e;
  constexpr double inf = std::numeric_limits<double>::infinity();
  e = {inf, -inf, inf, -inf, inf, -inf};
  for (const Vec3f& p : vertices) {
    const Vec3d q{p[0], p[1], p[2]};
    const double u = dot(q, frame.right), v = dot(q, frame.up), h = dot(q, frame.toward);
    e.u_min = std::min(e.u_min, u), e.u_max = std::max(e.u_max, u);
    e.v_min = std::min(e.v_min, v), e.v_max = std::max(e.v_max, v);
    e.h_min = std::min(e.h_min, h), e.h_max = std::max(e.h_max, h);
  }
  return e;
}

DepthBuffer render_depth(const std::vector<Vec3f>& vertices, const std::vector<Triangle>& triangles,
                         const ViewFrame& frame, const DepthGrid& grid, int threads) {
  DepthBuffer out;
  out.grid = grid;
  const std::size_t samples =
      static_cast<std::size_t>(grid.rows) * static_cast<std::size_t>(grid.cols);
  out.height.assign(samples, std::numeric_limits<float>::lowest());
  out.triangle.assign(samples, -1);
  if (samples == 0 || triangles.empty()) return out;
  std::vector<Projected> p(vertices.size());
  const int workers = detail::worker_count(threads, grid.rows, triangles.size() * 8 + samples);
  const double inv = 1.0 / grid.pitch;
  detail::parallel_rows(static_cast<int>(std::min<std::size_t>(vertices.size(), 1u << 30)), workers,
                        [&](int begin, int end, int) {
                          for (int i = begin; i < end; ++i) {
                            const Vec3d q{vertices[static_cast<std::size_t>(i)][0],
                                          vertices[static_cast<std::size_t>(i)][1],
                                          vertices[static_cast<std::size_t>(i)][2]};
                            p[static_cast<std::size_t>(i)] = {
                                (dot(q, frame.right) - grid.origin_u) * inv,
                                (dot(q, frame.up) - grid.origin_v) * inv, dot(q, frame.toward)};
                          }
                        });
  detail::parallel_rows(grid.rows, workers, [&](int row_begin, int row_end, int) {
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      const Projected& a = p[triangles[t][0]];
      const Projected& b = p[triangles[t][1]];
      const Projected& c = p[triangles[t][2]];
      const double v_lo = std::min({a.v, b.v, c.v}), v_hi = std::max({a.v, b.v, c.v});
      const int r0 = std::max(row_begin, static_cast<int>(std::ceil(v_lo)));
      const int r1 = std::min(row_end - 1, static_cast<int>(std::floor(v_hi)));
      if (r0 > r1) continue;
      const double u_lo = std::min({a.u, b.u, c.u}), u_hi = std::max({a.u, b.u, c.u});
      const int c0 = std::max(0, static_cast<int>(std::ceil(u_lo)));
      const int c1 = std::min(grid.cols - 1, static_cast<int>(std::floor(u_hi)));
      if (c0 > c1) continue;
      const double area = (b.u - a.u) * (c.v - a.v) - (b.v - a.v) * (c.u - a.u);
      if (area == 0) continue;  // seen edge-on
      const double s = area > 0 ? 1.0 : -1.0, inv_area = 1.0 / area;
      // Edge functions w_k = cross(e1 − e0, P − e0) of the edge opposite corner k, signed so the
      // inside is >= 0. Each edge is evaluated from its lower-numbered vertex, so two triangles
      // sharing it compute the same value with opposite signs: no sample on an edge falls
      // through both (watertight).
      struct Edge {
        const Projected* e0;
        const Projected* e1;
        double sign;
      } edge[3];
      for (int k = 0; k < 3; ++k) {
        std::uint32_t i = triangles[t][(k + 1) % 3], j = triangles[t][(k + 2) % 3];
        double sign = s;
        if (i > j) std::swap(i, j), sign = -s;
        edge[k] = {&p[i], &p[j], sign};
      }
      auto w = [&](int k, double u, double v) {
        const Edge& e = edge[k];
        return e.sign * ((e.e1->u - e.e0->u) * (v - e.e0->v) - (e.e1->v - e.e0->v) * (u - e.e0->u));
      };
      const auto id = static_cast<std::int32_t>(t);
      for (int r = r0; r <= r1; ++r) {
        std::size_t at = static_cast<std::size_t>(r) * static_cast<std::size_t>(grid.cols) +
                         static_cast<std::size_t>(c0);
        for (int col = c0; col <= c1; ++col, ++at) {
          const double w0 = w(0, col, r), w1 = w(1, col, r), w2 = w(2, col, r);
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          const auto h = static_cast<float>((w0 * a.h + w1 * b.h + w2 * c.h) * (s * inv_area));
          if (h > out.height[at]) {
            out.height[at] = h;
            out.triangle[at] = id;
          }
        }
      }
    }
  });
  return out;
}

}  // namespace basso
