// STL export: the file parses back to exactly the promised triangles, forms a closed 2-manifold
// (every directed edge once, its reverse once), has outward normals (positive signed volume equal
// to the volume under the surface), and its bounding box is width x height x (depth + base).
#include "basso/core/stl_export.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <tuple>

#include "core/image_files.h"
#include "support/random_heightfield.h"

namespace basso {
namespace {

using test::TempDir;
using Vertex = std::array<float, 3>;

struct Triangle {
  Vertex normal, a, b, c;
};

struct ParsedStl {
  std::string header;
  std::uint32_t count = 0;
  std::vector<Triangle> triangles;
};

ParsedStl parse_stl(const std::string& bytes) {
  ParsedStl out;
  EXPECT_GE(bytes.size(), 84u);
  out.header = bytes.substr(0, 80);
  std::memcpy(&out.count, bytes.data() + 80, 4);
  EXPECT_EQ(bytes.size(), 84 + 50ull * out.count);
  for (std::size_t pos = 84; pos + 50 <= bytes.size(); pos += 50) {
    Triangle t;
    std::memcpy(&t, bytes.data() + pos, 48);
    out.triangles.push_back(t);
  }
  return out;
}

Vertex sub(const Vertex& p, const Vertex& q) { return {p[0] - q[0], p[1] - q[1], p[2] - q[2]}; }
Vertex cross(const Vertex& u, const Vertex& v) {
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}
double dot(const Vertex& u, const Vertex& v) {
  return double(u[0]) * v[0] + double(u[1]) * v[1] + double(u[2]) * v[2];
}

Heightfield random_field(int rows, int cols, unsigned seed) {
  Heightfield f = test::random_heightfield(
      rows, cols, seed,
      {.pitch_mm = 0.5, .origin_x_mm = 10.0, .origin_y_mm = -4.0, .depth_mm = 3.0f});
  f.at(0, 0) = 0.0f;  // depth exactly 3 mm
  f.at(rows - 1, cols - 1) = -3.0f;
  return f;
}

// Volume between the triangulated surface and the base plane, computed from the field.
double expected_volume(const Heightfield& f, double base_z) {
  const double half_cell = f.pitch_mm * f.pitch_mm / 2;
  double v = 0;
  for (int r = 0; r + 1 < f.rows; ++r)
    for (int c = 0; c + 1 < f.cols; ++c) {
      const double h00 = f.at(r, c) - base_z, h10 = f.at(r, c + 1) - base_z;
      const double h01 = f.at(r + 1, c) - base_z, h11 = f.at(r + 1, c + 1) - base_z;
      v += half_cell * (h00 + h10 + h11) / 3 + half_cell * (h00 + h11 + h01) / 3;
    }
  return v;
}

void check_solid(const Heightfield& f, const StlOptions& options) {
  TempDir dir;
  auto summary = write_stl(f, dir.file("s.stl"), options);
  ASSERT_TRUE(summary) << summary.error().to_string();
  const ParsedStl stl = parse_stl(test::read_file(dir.file("s.stl")));
  const std::uint64_t expected =
      2ull * (f.rows - 1) * (f.cols - 1) + 6ull * (f.rows - 1) + 6ull * (f.cols - 1);
  ASSERT_EQ(stl.count, expected);
  ASSERT_EQ(stl.triangles.size(), expected);
  EXPECT_EQ(summary->triangles, expected);
  EXPECT_EQ(stl_triangle_count(f.rows, f.cols), expected);
  EXPECT_NE(stl.header.rfind("solid", 0), 0u) << "binary STL header must not start with 'solid'";

  // Edge manifold: every directed edge exactly once and its reverse exactly once.
  std::map<std::pair<Vertex, Vertex>, int> directed;
  Vertex lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  double signed_volume = 0;
  for (const Triangle& t : stl.triangles) {
    const Vertex* v[3] = {&t.a, &t.b, &t.c};
    for (int i = 0; i < 3; ++i) {
      ++directed[{*v[i], *v[(i + 1) % 3]}];
      for (int k = 0; k < 3; ++k)
        lo[k] = std::min(lo[k], (*v[i])[k]), hi[k] = std::max(hi[k], (*v[i])[k]);
    }
    const Vertex n = cross(sub(t.b, t.a), sub(t.c, t.a));
    const double len = std::sqrt(dot(n, n));
    ASSERT_GT(len, 0) << "degenerate triangle";
    EXPECT_GT(dot(n, t.normal) / len, 0.999) << "stored normal disagrees with the winding";
    signed_volume += dot(t.a, cross(t.b, t.c)) / 6.0;
  }
  for (const auto& [edge, uses] : directed) {
    ASSERT_EQ(uses, 1) << "directed edge used twice";
    auto reverse = directed.find({edge.second, edge.first});
    ASSERT_NE(reverse, directed.end()) << "edge without a neighbour: the solid is open";
  }

  const auto [min_h, max_h] = std::ranges::minmax(f.heights);
  const double base_z = min_h - options.base_thickness_mm;
  EXPECT_NEAR(signed_volume, expected_volume(f, base_z), 1e-4 * expected_volume(f, base_z));
  EXPECT_GT(signed_volume, 0) << "normals point inwards";
  EXPECT_NEAR(lo[0], f.origin_x_mm, 1e-4);
  EXPECT_NEAR(hi[0] - lo[0], f.width_mm(), 1e-4);
  EXPECT_NEAR(lo[1], f.origin_y_mm, 1e-4);
  EXPECT_NEAR(hi[1] - lo[1], f.height_mm(), 1e-4);
  EXPECT_NEAR(hi[2] - lo[2], (max_h - min_h) + options.base_thickness_mm, 1e-4);
  EXPECT_NEAR(summary->min_z_mm, base_z, 1e-5);
  EXPECT_NEAR(summary->max_z_mm, max_h, 1e-6);
}

TEST(StlExport, RandomFieldsAreClosedOutwardSolids) {
  unsigned seed = 1;
  for (auto [rows, cols] : {std::pair{2, 2}, {2, 7}, {9, 2}, {7, 5}, {30, 41}}) {
    SCOPED_TRACE(std::to_string(rows) + " x " + std::to_string(cols));
    check_solid(random_field(rows, cols, seed++), {});
  }
}

TEST(StlExport, BaseThicknessSetsTheBoundingBox) {
  Heightfield f = random_field(12, 9, 42);
  f.mask.assign(f.size(), 1);
  f.mask[5] = 0;  // a mask does not change the solid
  for (double base : {0.01, 2.0, 15.5}) {
    StlOptions options;
    options.base_thickness_mm = base;
    check_solid(f, options);
  }
}

TEST(StlExport, FlatFieldIsABox) {
  TempDir dir;
  const Heightfield f(3, 4, 2.0, -1.0f);
  auto summary = write_stl(f, dir.file("box.stl"), {.base_thickness_mm = 2.0});
  ASSERT_TRUE(summary);
  EXPECT_DOUBLE_EQ(summary->max_x_mm - summary->min_x_mm, 6.0);
  EXPECT_DOUBLE_EQ(summary->max_y_mm - summary->min_y_mm, 4.0);
  EXPECT_DOUBLE_EQ(summary->max_z_mm - summary->min_z_mm, 2.0);
  check_solid(f, {});
}

TEST(StlExport, HeaderStartingWithSolidIsPrefixed) {
  TempDir dir;
  StlOptions options;
  options.header = "solid thing";
  ASSERT_TRUE(write_stl(Heightfield(2, 2, 1.0), dir.file("h.stl"), options));
  EXPECT_EQ(test::read_file(dir.file("h.stl")).substr(0, 17), "basso solid thing");
}

TEST(StlExportErrors, BadInputsAreRefused) {
  TempDir dir;
  const std::string path = dir.file("x.stl");
  auto field_of = [&](const Heightfield& f, double base) {
    auto r = write_stl(f, path, {.base_thickness_mm = base});
    EXPECT_FALSE(r);
    return r ? std::string("ok") : r.error().field;
  };
  EXPECT_EQ(field_of(Heightfield(1, 5, 0.1), 2.0), "heightfield");
  EXPECT_EQ(field_of(Heightfield(5, 1, 0.1), 2.0), "heightfield");
  EXPECT_EQ(field_of(Heightfield(3, 3, 0.0), 2.0), "pitch_mm");
  for (double base : {0.0, -1.0, std::nan(""), 1e9})
    EXPECT_EQ(field_of(Heightfield(3, 3, 0.1), base), "base_thickness_mm");
  Heightfield nan_field(3, 3, 0.1);
  nan_field.at(2, 2) = std::nanf("");
  EXPECT_EQ(field_of(nan_field, 2.0), "heights");
  EXPECT_FALSE(std::filesystem::exists(path));

  auto io = write_stl(Heightfield(3, 3, 0.1), dir.file("no/such/dir.stl"));
  ASSERT_FALSE(io);
  EXPECT_EQ(io.error().code, ErrorCode::io_error);
  EXPECT_EQ(io.error().file, dir.file("no/such/dir.stl"));
}

}  // namespace
}  // namespace basso
