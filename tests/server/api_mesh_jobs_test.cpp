// Mesh jobs over real HTTP: a 3D model (STL, OBJ, PLY, OFF by content type or extension) runs
// relief → toolpath → dry run like a picture; every bad model is a 4xx with a JSON error naming
// the problem, and the daemon keeps serving.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "server/daemon_fixture.h"
#include "support/mesh_fixtures.h"

namespace basso::server {
namespace {

class ApiMeshJobs : public test::DaemonFixture {
 protected:
  void SetUp() override {
    start(R"("limits": {"max_mesh_triangles": 20000, "max_mesh_bytes": 2000000})");
  }

  static std::string spec(
      const std::string& mesh_relief = R"({"width_mm": 40, "pitch_mm": 0.25, "depth_mm": 3})") {
    return R"({"dry_run": true, "mesh_relief": )" + mesh_relief + R"(,
        "stock": {"width_mm": 50, "height_mm": 50, "thickness_mm": 12}, "relief": {"x_mm": 5, "y_mm": 5},
        "operations": [{"strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 0.8}]})";
  }
  void expect_refused(const HttpResponse& r, const std::string& fragment) {
    EXPECT_GE(r.status, 400) << r.body;
    EXPECT_LT(r.status, 500) << r.body;
    auto j = json_of(r);
    ASSERT_TRUE(j.is_object()) << r.body;
    EXPECT_NE(j["error"]["message"].get<std::string>().find(fragment), std::string::npos) << r.body;
    EXPECT_EQ(call("GET", "/api/health").status, 200);  // still serving
  }
};

TEST_F(ApiMeshJobs, StlJobRunsReliefToolpathAndDryRun) {
  const Mesh model = basso::test::bumpy_sphere(64, 32, 0.03, 6);
  auto created = submit(basso::test::stl_binary(model), "model/stl", "sphere.stl", spec());
  ASSERT_EQ(created.status, 201) << created.body;
  EXPECT_EQ(json_of(created)["input_kind"], "mesh");
  const std::int64_t id = json_of(created)["id"];
  auto ready = wait_state(id, "ready", std::chrono::seconds(120));
  ASSERT_EQ(ready["state"], "ready") << ready.dump();
  auto report = json_of(call("GET", "/api/jobs/" + std::to_string(id) + "/files/report.json"));
  EXPECT_EQ(report["input_kind"], "mesh");
  EXPECT_EQ(report["mesh"]["triangles"], model.triangles.size());
  EXPECT_EQ(report["mesh"]["welded_vertices"], 3 * model.triangles.size() - model.vertices.size());
  EXPECT_EQ(report["mesh"]["boundary_loops"], 0);
  EXPECT_EQ(report["mesh"]["non_manifold_edges"], 0);
  EXPECT_NEAR(report["relief"]["z_min_mm"].get<double>(), -3.0, 1e-4);
  EXPECT_EQ(report["relief"]["cols"], 161);
  EXPECT_TRUE(report.contains("dry_run")) << report.dump();
  for (const char* file : {"relief.png", "relief.stl", "preview.png", "program.nc", "carved.png"})
    EXPECT_EQ(call("GET", "/api/jobs/" + std::to_string(id) + "/files/" + file).status, 200)
        << file;
}

// Issue 15: the sunken kinds run relief → toolpath → dry run like a bas relief; the relief's
// background is exactly 0 (the uncut stock top) and everything is <= 0.
TEST_F(ApiMeshJobs, SunkenKindsRunReliefToolpathAndDryRun) {
  const std::string model = basso::test::stl_binary(basso::test::torus(2.0, 0.6, 48, 24));
  for (const char* kind : {"sunken-lines", "sunken"}) {
    SCOPED_TRACE(kind);
    auto created = submit(model, "model/stl", "torus.stl",
                          spec(std::string(R"({"kind": ")") + kind +
                               R"(", "width_mm": 40, "pitch_mm": 0.25, "depth_mm": 1.5})"));
    ASSERT_EQ(created.status, 201) << created.body;
    const std::string job = "/api/jobs/" + std::to_string(json_of(created)["id"].get<int>());
    auto ready = wait_state(json_of(created)["id"], "ready", std::chrono::seconds(120));
    ASSERT_EQ(ready["state"], "ready") << ready.dump();
    auto report = json_of(call("GET", job + "/files/report.json"));
    EXPECT_EQ(report["relief"]["kind"], kind);
    EXPECT_EQ(report["relief"]["depth_mm"], 1.5);
    EXPECT_GT(report["relief"]["lines"]["contour"].get<int>(), 0) << report.dump();
    EXPECT_LE(report["relief"]["z_max_mm"].get<double>(), 0.0);
    if (std::string(kind) == "sunken-lines") {  // no mask: the range covers the background, at 0
      EXPECT_EQ(report["relief"]["z_max_mm"].get<double>(), 0.0);
    }
    EXPECT_GE(report["relief"]["z_min_mm"].get<double>(), -1.5 - 1e-4);
    EXPECT_TRUE(report.contains("dry_run")) << report.dump();
    EXPECT_EQ(call("GET", job + "/files/program.nc").status, 200);
  }
}

TEST_F(ApiMeshJobs, ABadSunkenOptionIsRefusedWithItsField) {
  const std::string model = basso::test::obj_text(basso::test::icosphere(1));
  auto kind = submit(model, "model/obj", "a.obj", spec(R"({"kind": "intaglio"})"));
  expect_refused(kind, "bas, high, sunken-lines or sunken");
  EXPECT_EQ(json_of(kind)["error"]["field"], "mesh_relief.kind");
  auto crease =
      submit(model, "model/obj", "a.obj", spec(R"({"kind": "sunken-lines", "crease_deg": 0})"));
  expect_refused(crease, "(0, 180)");
  EXPECT_EQ(json_of(crease)["error"]["field"], "mesh_relief.crease_deg");
}

TEST_F(ApiMeshJobs, ObjPlyAndOffByTypeOrExtension) {
  const Mesh model = basso::test::icosphere(3, 1.0);
  const std::tuple<std::string, const char*, const char*> inputs[] = {
      {basso::test::obj_text(model), "model/obj", "ball.obj"},
      {basso::test::ply_bytes(model, basso::test::PlyEncoding::little), "application/ply",
       "ball.ply"},
      {basso::test::off_text(model), "application/octet-stream", "ball.off"},
      {basso::test::stl_ascii(model, "\tball"), "text/plain", "ball.stl"},
      {basso::test::ply_bytes(model, basso::test::PlyEncoding::big), "application/octet-stream",
       "noname"}};
  for (const auto& [bytes, type, name] : inputs) {
    auto r = submit(bytes, type, name,
                    spec(R"({"width_mm": 30, "pitch_mm": 0.5, "kind": "high", "sf": 0.1})"));
    ASSERT_EQ(r.status, 201) << name << ": " << r.body;
    EXPECT_EQ(json_of(r)["input_kind"], "mesh") << name;
    auto ready = wait_state(json_of(r)["id"], "ready", std::chrono::seconds(120));
    EXPECT_EQ(ready["state"], "ready") << name << ": " << ready.dump();
  }
}

TEST_F(ApiMeshJobs, EveryBadModelIsRefusedWithItsReason) {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  std::string huge_stl(84 + 50, '\0');
  const std::uint32_t billions = 4'000'000'000u;
  std::memcpy(huge_stl.data() + 80, &billions, 4);
  std::string truncated = basso::test::stl_binary(basso::test::icosphere(1));
  truncated.resize(truncated.size() - 9);
  Mesh nan = basso::test::icosphere(1);
  nan.vertices[0][2] = NAN;
  const std::tuple<std::string, const char*, const char*, const char*> bad[] = {
      {"solid x\nendsolid x\n", "model/stl", "e.stl", "no triangles"},
      {v, "model/obj", "no_faces.obj", "no triangles"},
      {v + "f 0 1 2\n", "model/obj", "zero.obj", "face index 0"},
      {v + "f 1 2 5\n", "model/obj", "range.obj", "out of range"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n", "model/off", "range.off", "out of range"},
      {"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float "
       "x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" +
           std::string(64, '\0'),
       "application/ply", "huge.ply", "more than the 64 bytes"},
      {huge_stl, "model/stl", "huge.stl", "truncated binary STL"},
      {truncated, "model/stl", "cut.stl", "truncated binary STL"},
      {basso::test::stl_binary(nan), "model/stl", "nan.stl", "NaN or infinite"},
      {"v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n", "model/obj", "line.obj", "zero area"},
      {basso::test::stl_binary(basso::test::icosphere(5)), "model/stl", "many.stl",
       "over the limit of 20000"},
      {"not a mesh", "model/stl", "junk.stl", "not an STL file"}};
  for (const auto& [bytes, type, name, fragment] : bad) {
    SCOPED_TRACE(name);
    expect_refused(submit(bytes, type, name, spec()), fragment);
  }
  // Options: 422 naming the field.
  auto lambda = submit(basso::test::obj_text(basso::test::icosphere(1)), "model/obj", "a.obj",
                       spec(R"({"lambda": -1})"));
  expect_refused(lambda, "[0, 10]");
  EXPECT_EQ(json_of(lambda)["error"]["field"], "mesh_relief.lambda");
  auto view = submit(basso::test::obj_text(basso::test::icosphere(1)), "model/obj", "a.obj",
                     spec(R"({"view": "sideways"})"));
  expect_refused(view, "not a direction");
  EXPECT_EQ(json_of(view)["error"]["field"], "mesh_relief.view");
  expect_refused(
      submit(basso::test::obj_text(basso::test::icosphere(1)), "image/png", "a.png", spec()),
      "not an image");
}

TEST_F(ApiMeshJobs, AViewThatSeesNothingFailsTheJobAndTheDaemonGoesOn) {
  const std::string plate = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  for (const char* kind : {"bas", "sunken-lines", "sunken"}) {
    SCOPED_TRACE(kind);
    auto r =
        submit(plate, "model/obj", "plate.obj",
               spec(std::string(R"({"view": "+x", "width_mm": 40, "kind": ")") + kind + "\"}"));
    ASSERT_EQ(r.status, 201) << r.body;
    auto failed = wait_state(json_of(r)["id"], "failed", std::chrono::seconds(60));
    ASSERT_EQ(failed["state"], "failed") << failed.dump();
    EXPECT_NE(failed["error"]["message"].get<std::string>().find("the view sees nothing"),
              std::string::npos)
        << failed.dump();
  }
  auto next = submit(test::square_program(), "text/x-gcode", "a.nc", R"({"dry_run": true})");
  EXPECT_EQ(wait_state(json_of(next)["id"], "ready")["state"], "ready");
}

}  // namespace
}  // namespace basso::server
