// Mesh readers: the same model through every format, the STL dialects, and every bad input the
// issue lists (empty, no triangles, indices out of range / 0, counts larger than the file checked
// before allocating, truncated binaries, NaN/inf), each with an error naming the file.
#include "basso/core/mesh_io.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cmath>
#include <cstring>

#include "basso/core/mesh_clean.h"
#include "support/mesh_fixtures.h"
#include "support/temp_dir.h"

namespace basso {
namespace {

using test::TempDir;

Result<Mesh> parse(const std::string& bytes, MeshFormat format) {
  return parse_mesh(bytes, format, "model.x");
}

void expect_error(const Result<Mesh>& r, const std::string& fragment,
                  ErrorCode code = ErrorCode::bad_format) {
  ASSERT_FALSE(r.has_value()) << "expected an error containing '" << fragment << "'";
  EXPECT_EQ(r.error().code, code) << r.error().to_string();
  EXPECT_NE(r.error().message.find(fragment), std::string::npos) << r.error().to_string();
  EXPECT_EQ(r.error().file, "model.x");
}

long peak_rss_kb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

Mesh cleaned(const Mesh& m) {
  auto c = clean_mesh(m, "m");
  EXPECT_TRUE(c.has_value()) << c.error().to_string();
  return c ? c->mesh : Mesh{};
}

TEST(MeshIo, SameModelFromEveryFormat) {
  const Mesh ico = test::icosphere(2, 3.0, {1, 2, 3});
  const Mesh reference = cleaned(ico);
  const std::pair<std::string, MeshFormat> files[] = {
      {test::stl_binary(ico), MeshFormat::stl},
      {test::stl_ascii(ico), MeshFormat::stl},
      {test::obj_text(ico), MeshFormat::obj},
      {test::obj_text(ico, true), MeshFormat::obj},
      {test::off_text(ico), MeshFormat::off},
      {test::ply_bytes(ico, test::PlyEncoding::ascii), MeshFormat::ply},
      {test::ply_bytes(ico, test::PlyEncoding::little), MeshFormat::ply},
      {test::ply_bytes(ico, test::PlyEncoding::big), MeshFormat::ply},
  };
  for (const auto& [bytes, format] : files) {
    auto m = parse(bytes, format);
    ASSERT_TRUE(m.has_value()) << to_string(format) << ": " << m.error().to_string();
    EXPECT_EQ(m->triangles.size(), ico.triangles.size());
    EXPECT_EQ(cleaned(*m), reference) << to_string(format);
    EXPECT_EQ(sniff_mesh_format(bytes), format);
  }
}

TEST(MeshIo, AsciiStlWithAnyWhitespaceAfterSolid) {
  const Mesh ico = test::icosphere(1);
  for (const std::string after : {"\tname", "\t", "\r\n", "\n", " ", "  two spaces"}) {
    auto m = parse(test::stl_ascii(ico, after), MeshFormat::stl);
    ASSERT_TRUE(m.has_value()) << m.error().to_string();
    EXPECT_EQ(m->triangles.size(), ico.triangles.size());
    EXPECT_EQ(cleaned(*m), cleaned(ico));
  }
}

TEST(MeshIo, BinaryStlWhoseHeaderStartsWithSolid) {
  const Mesh ico = test::icosphere(1);
  auto m = parse(test::stl_binary(ico, "solid exported by a CAD program"), MeshFormat::stl);
  ASSERT_TRUE(m.has_value()) << m.error().to_string();
  EXPECT_EQ(cleaned(*m), cleaned(ico));
}

TEST(MeshIo, EmptyAndTriangleFreeFilesSayNoTriangles) {
  expect_error(parse("", MeshFormat::stl), "no triangles");
  expect_error(parse("solid x\nendsolid x\n", MeshFormat::stl), "no triangles");
  expect_error(parse("# nothing\nv 0 0 0\n", MeshFormat::obj), "no triangles");
  expect_error(parse("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", MeshFormat::off), "no triangles");
  expect_error(parse("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float "
                     "y\nproperty float z\n"
                     "end_header\n",
                     MeshFormat::ply),
               "no triangles");
  std::string zero(84, '\0');
  expect_error(parse(zero, MeshFormat::stl), "no triangles");
}

TEST(MeshIo, TruncatedBinaryStl) {
  std::string bytes = test::stl_binary(test::icosphere(1));
  bytes.resize(bytes.size() - 7);
  expect_error(parse(bytes, MeshFormat::stl), "truncated binary STL");
}

TEST(MeshIo, HugeDeclaredCountsAreRefusedBeforeAllocating) {
  const long before = peak_rss_kb();
  std::string stl(84 + 50, '\0');
  const std::uint32_t n = 4'000'000'000u;
  std::memcpy(stl.data() + 80, &n, 4);
  expect_error(parse(stl, MeshFormat::stl), "truncated binary STL");
  expect_error(
      parse("ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
            "property float y\nproperty float z\nelement face 4000000000\nproperty list uchar int "
            "vertex_indices\nend_header\n" +
                std::string(100, '\0'),
            MeshFormat::ply),
      "more than the 100 bytes");
  expect_error(parse("ply\nformat ascii 1.0\nelement vertex 99999999999999\nproperty float "
                     "x\nproperty float y\n"
                     "property float z\nelement face 1\nproperty list uchar int "
                     "vertex_indices\nend_header\n0 0 0\n",
                     MeshFormat::ply),
               "declares 99999999999999 rows");
  expect_error(parse("OFF\n4000000000 4000000000 0\n0 0 0\n", MeshFormat::off),
               "more than the file");
  // Nothing of the declared size was allocated (peak memory grew by far less than 200 MB).
  EXPECT_LT(peak_rss_kb() - before, 200 * 1024);
}

// libFuzzer's mesh target (docs/reliability.md): rows of an element without properties take no
// bytes, so the size check let any count through and the reader looped over 10^14 empty rows.
TEST(MeshIo, RegressionPlyElementWithRowsButNoPropertiesHung) {
  for (const char* format : {"ascii", "binary_little_endian"})
    expect_error(parse(std::string("ply\nformat ") + format +
                           " 1.0\nelement junk 100000000000000\nelement vertex 3\nproperty float "
                           "x\nproperty float y\nproperty float z\nelement face 1\nproperty list "
                           "uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                       MeshFormat::ply),
                 "element 'junk' declares 100000000000000 rows but no properties");
}

TEST(MeshIo, ObjIndexErrors) {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  auto zero = parse(v + "f 0 1 2\n", MeshFormat::obj);
  expect_error(zero, "face index 0");
  EXPECT_EQ(zero.error().line, 4);
  auto high = parse(v + "f 1 2 4\n", MeshFormat::obj);
  expect_error(high, "face index 4 is out of range (the file has 3 vertices)");
  EXPECT_EQ(high.error().line, 4);
  expect_error(parse(v + "f -1 -2 -4\n", MeshFormat::obj), "points before the first vertex");
  expect_error(parse(v + "f 1 2\n", MeshFormat::obj), "at least 3 corners");
  expect_error(parse(v + "f 1 a 2\n", MeshFormat::obj), "is not an index");
  // Relative indices and faces before their vertices are fine.
  auto rel = parse(v + "f -3 -2 -1\n", MeshFormat::obj);
  ASSERT_TRUE(rel.has_value());
  EXPECT_EQ(rel->triangles[0], (Triangle{0, 1, 2}));
  auto forward = parse("f 1 2 3\n" + v, MeshFormat::obj);
  ASSERT_TRUE(forward.has_value()) << forward.error().to_string();
}

TEST(MeshIo, IndicesOutOfRangeInPlyAndOff) {
  expect_error(parse("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", MeshFormat::off),
               "face index 3 is out of range");
  expect_error(parse("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                     "y\nproperty float z\n"
                     "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 "
                     "0 0\n0 1 0\n3 0 1 7\n",
                     MeshFormat::ply),
               "vertex index 7, out of range (3 vertices)");
  expect_error(parse("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                     "y\nproperty float z\n"
                     "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 "
                     "0 0\n0 1 0\n3 0 -1 2\n",
                     MeshFormat::ply),
               "out of range");
}

TEST(MeshIo, TruncatedPlyBody) {
  std::string bytes = test::ply_bytes(test::icosphere(1), test::PlyEncoding::little);
  bytes.resize(bytes.size() - 5);
  expect_error(parse(bytes, MeshFormat::ply), "truncated or malformed PLY body");
  expect_error(parse("ply\nformat ascii 1.0\nelement vertex 3\n", MeshFormat::ply),
               "no 'end_header'");
}

TEST(MeshIo, NanAndInfinityAreRejectedInEveryFormat) {
  Mesh bad = test::icosphere(0);
  bad.vertices[3][1] = std::nanf("");
  expect_error(parse(test::stl_binary(bad), MeshFormat::stl), "NaN or infinite");
  expect_error(parse(test::stl_ascii(bad), MeshFormat::stl), "NaN or infinite");
  expect_error(parse(test::obj_text(bad), MeshFormat::obj), "NaN or infinite");
  expect_error(parse(test::off_text(bad), MeshFormat::off), "NaN or infinite");
  expect_error(parse(test::ply_bytes(bad, test::PlyEncoding::ascii), MeshFormat::ply),
               "NaN or infinite");
  bad.vertices[3][1] = INFINITY;
  expect_error(parse(test::ply_bytes(bad, test::PlyEncoding::big), MeshFormat::ply),
               "NaN or infinite");
  expect_error(parse("v 0 0 inf\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", MeshFormat::obj), "NaN or infinite");
}

TEST(MeshIo, NonConvexObjPolygonIsEarClipped) {
  // An L-shaped hexagon (area 3) whose fan from the first corner would leave the shape.
  const std::string obj = "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 3 4 5 6 1 2\n";
  auto m = parse(obj, MeshFormat::obj);
  ASSERT_TRUE(m.has_value()) << m.error().to_string();
  ASSERT_EQ(m->triangles.size(), 4u);
  double area = 0;
  for (const Triangle& t : m->triangles) {
    const Vec3f &a = m->vertices[t[0]], &b = m->vertices[t[1]], &c = m->vertices[t[2]];
    const double signed_area =
        0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    EXPECT_GT(signed_area, 0) << "every triangle keeps the polygon's orientation";
    area += signed_area;
  }
  EXPECT_DOUBLE_EQ(area, 3.0);
}

TEST(MeshIo, LoadMeshByExtensionAndByContent) {
  TempDir dir;
  const Mesh ico = test::icosphere(1);
  dir.write("a.STL", test::stl_binary(ico));
  dir.write("noext", test::off_text(ico));
  dir.write("empty.stl", "");
  dir.write("junk.bin", "hello world, not a mesh at all");
  for (const char* name : {"a.STL", "noext"}) {
    auto m = load_mesh(dir.file(name));
    ASSERT_TRUE(m.has_value()) << m.error().to_string();
    EXPECT_EQ(m->triangles.size(), ico.triangles.size());
  }
  auto empty = load_mesh(dir.file("empty.stl"));
  ASSERT_FALSE(empty.has_value());
  EXPECT_NE(empty.error().message.find("no triangles"), std::string::npos);
  EXPECT_EQ(empty.error().file, dir.file("empty.stl"));
  auto junk = load_mesh(dir.file("junk.bin"));
  ASSERT_FALSE(junk.has_value());
  EXPECT_EQ(junk.error().code, ErrorCode::bad_format);
  EXPECT_EQ(load_mesh(dir.file("missing.obj")).error().code, ErrorCode::file_not_found);
  auto big = load_mesh(dir.file("a.STL"), {.max_bytes = 100});
  ASSERT_FALSE(big.has_value());
  EXPECT_EQ(big.error().code, ErrorCode::too_large);
  auto many = load_mesh(dir.file("a.STL"), {.max_triangles = 10});
  ASSERT_FALSE(many.has_value());
  EXPECT_EQ(many.error().code, ErrorCode::too_large);
}

// Regression: Blender 2.47's PLY exporter writes a header line without "comment" (assimp's
// models/PLY/Wuson.ply); it is skipped like a comment.
TEST(MeshIo, PlyHeaderWithABareCommentLine) {
  auto m = parse(
      "ply\nformat ascii 1.0\nCreated by Blender3D 247 - www.blender.org, source file: \n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uchar uint vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
      MeshFormat::ply);
  ASSERT_TRUE(m.has_value()) << m.error().to_string();
  EXPECT_EQ(m->triangles.size(), 1u);
}

}  // namespace
}  // namespace basso
