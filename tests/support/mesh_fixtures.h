#pragma once
// Synthetic meshes for tests and benchmarks (icosphere, box, torus, bumpy lat-long sphere) and
// writers for every mesh format basso reads, so the same model can be fed through each reader.
// Header-only; shared by tests/core, tests/server, tests/e2e and tests/bench.

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

#include "basso/core/mesh.h"

namespace basso::test {

// Icosphere of radius r centred at c, `levels` subdivisions (20·4^levels triangles), outward.
inline Mesh icosphere(int levels, double r = 1.0, Vec3f c = {0, 0, 0}) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<std::array<double, 3>> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                          {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                          {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Triangle> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                             {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                             {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                             {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : v) {
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (double& x : p) x /= n;
  }
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto middle = [&](std::uint32_t a, std::uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      std::array<double, 3> m{};
      for (int k = 0; k < 3; ++k) m[k] = v[a][k] + v[b][k];
      const double n = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
      for (double& x : m) x /= n;
      v.push_back(m);
      return mid[key] = static_cast<std::uint32_t>(v.size() - 1);
    };
    std::vector<Triangle> g;
    for (const Triangle& q : f) {
      const std::uint32_t a = middle(q[0], q[1]), b = middle(q[1], q[2]), d = middle(q[2], q[0]);
      g.push_back({q[0], a, d});
      g.push_back({q[1], b, a});
      g.push_back({q[2], d, b});
      g.push_back({a, b, d});
    }
    f = std::move(g);
  }
  Mesh m;
  for (const auto& p : v)
    m.vertices.push_back({static_cast<float>(c[0] + r * p[0]), static_cast<float>(c[1] + r * p[1]),
                          static_cast<float>(c[2] + r * p[2])});
  m.triangles = std::move(f);
  return m;
}

// Axis-aligned box [lo, hi], 12 triangles, outward.
inline Mesh box(Vec3f lo, Vec3f hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(
        {(i & 1) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1], (i & 4) ? hi[2] : lo[2]});
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// Torus around z: major radius R, minor radius r, n × m quads split in two.
inline Mesh torus(double R, double r, int n, int m) {
  Mesh t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * std::numbers::pi * i / n, v = 2 * std::numbers::pi * j / m;
      t.vertices.push_back({static_cast<float>((R + r * std::cos(v)) * std::cos(u)),
                            static_cast<float>((R + r * std::cos(v)) * std::sin(u)),
                            static_cast<float>(r * std::sin(v))});
    }
  auto id = [&](int i, int j) {
    return static_cast<std::uint32_t>(((i + n) % n) * m + (j + m) % m);
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      t.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

// Lat-long sphere of radius 1 with bumps r = 1 + amp·sin(k·θ)·sin(k·φ) (θ longitude, φ polar),
// nu × nv grid: 2·nu·(nv − 1) triangles (nu = 448, nv = 161 → 143 360; nu = 1416, nv = 354 →
// 999 696). amp = 0 gives the plain sphere.
inline Mesh bumpy_sphere(int nu, int nv, double amp = 0.01, int k = 24) {
  Mesh s;
  auto radius = [&](double th, double ph) { return 1 + amp * std::sin(k * th) * std::sin(k * ph); };
  s.vertices.push_back({0, 0, 1});
  for (int j = 1; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double th = 2 * std::numbers::pi * i / nu, ph = std::numbers::pi * j / nv,
                   rr = radius(th, ph);
      s.vertices.push_back({static_cast<float>(rr * std::sin(ph) * std::cos(th)),
                            static_cast<float>(rr * std::sin(ph) * std::sin(th)),
                            static_cast<float>(rr * std::cos(ph))});
    }
  s.vertices.push_back({0, 0, -1});
  const auto south = static_cast<std::uint32_t>(s.vertices.size() - 1);
  auto id = [&](int j, int i) { return static_cast<std::uint32_t>(1 + (j - 1) * nu + (i % nu)); };
  for (int i = 0; i < nu; ++i) s.triangles.push_back({0, id(1, i), id(1, i + 1)});
  for (int j = 1; j + 1 < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      s.triangles.push_back({id(j, i), id(j + 1, i), id(j + 1, i + 1)});
      s.triangles.push_back({id(j, i), id(j + 1, i + 1), id(j, i + 1)});
    }
  for (int i = 0; i < nu; ++i) s.triangles.push_back({id(nv - 1, i), south, id(nv - 1, i + 1)});
  return s;
}

// --- writers (bytes) --------------------------------------------------------------------------

inline std::string stl_binary(const Mesh& m, const std::string& header = "test mesh") {
  std::string out(84, '\0');
  std::memcpy(out.data(), header.data(), std::min<std::size_t>(header.size(), 80));
  const auto n = static_cast<std::uint32_t>(m.triangles.size());
  std::memcpy(out.data() + 80, &n, 4);
  out.reserve(84 + 50ull * n);
  for (const Triangle& t : m.triangles) {
    char rec[50] = {};
    for (int k = 0; k < 3; ++k) std::memcpy(rec + 12 + 12 * k, m.vertices[t[k]].data(), 12);
    out.append(rec, 50);
  }
  return out;
}

inline std::string stl_ascii(const Mesh& m, const std::string& after_solid = " test") {
  std::ostringstream o;
  o.precision(9);
  o << "solid" << after_solid << "\n";
  for (const Triangle& t : m.triangles) {
    o << "  facet normal 0 0 0\n    outer loop\n";
    for (std::uint32_t i : t)
      o << "      vertex " << m.vertices[i][0] << " " << m.vertices[i][1] << " " << m.vertices[i][2]
        << "\n";
    o << "    endloop\n  endfacet\n";
  }
  o << "endsolid test\n";
  return o.str();
}

inline std::string obj_text(const Mesh& m, bool negative = false) {
  std::ostringstream o;
  o.precision(9);
  o << "# test mesh\no test\n";
  if (!negative) {
    for (const Vec3f& v : m.vertices) o << "v " << v[0] << " " << v[1] << " " << v[2] << "\n";
    for (const Triangle& t : m.triangles)
      o << "f " << t[0] + 1 << "/1 " << t[1] + 1 << "//2 " << t[2] + 1 << "\n";
    return o.str();
  }
  for (const Triangle& t :
       m.triangles) {  // each face after its own three vertices, indices -3 -2 -1
    for (std::uint32_t i : t)
      o << "v " << m.vertices[i][0] << " " << m.vertices[i][1] << " " << m.vertices[i][2] << "\n";
    o << "f -3 -2 -1\n";
  }
  return o.str();
}

inline std::string off_text(const Mesh& m) {
  std::ostringstream o;
  o.precision(9);
  o << "OFF\n# test mesh\n" << m.vertices.size() << " " << m.triangles.size() << " 0\n";
  for (const Vec3f& v : m.vertices) o << v[0] << " " << v[1] << " " << v[2] << "\n";
  for (const Triangle& t : m.triangles) o << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  return o.str();
}

enum class PlyEncoding { ascii, little, big };
inline std::string ply_bytes(const Mesh& m, PlyEncoding enc) {
  std::ostringstream o;
  o.precision(9);
  o << "ply\nformat "
    << (enc == PlyEncoding::ascii    ? "ascii"
        : enc == PlyEncoding::little ? "binary_little_endian"
                                     : "binary_big_endian")
    << " 1.0\ncomment test mesh\nelement vertex " << m.vertices.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << m.triangles.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string out = o.str();
  auto put = [&](auto value) {
    char raw[sizeof value];
    std::memcpy(raw, &value, sizeof value);
    if (enc == PlyEncoding::big)
      for (std::size_t i = 0; i < sizeof value / 2; ++i)
        std::swap(raw[i], raw[sizeof value - 1 - i]);
    out.append(raw, sizeof value);
  };
  if (enc == PlyEncoding::ascii) {
    std::ostringstream b;
    b.precision(9);
    for (const Vec3f& v : m.vertices) b << v[0] << " " << v[1] << " " << v[2] << "\n";
    for (const Triangle& t : m.triangles) b << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
    return out + b.str();
  }
  for (const Vec3f& v : m.vertices)
    for (float x : v) put(x);
  for (const Triangle& t : m.triangles) {
    put(std::uint8_t{3});
    for (std::uint32_t i : t) put(static_cast<std::int32_t>(i));
  }
  return out;
}

}  // namespace basso::test
