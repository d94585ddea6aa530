// End to end: `basso relief MODEL` and `basso mesh-info MODEL` on mesh files in a temporary
// folder — a model becomes heightmap + sidecar + STL + preview with its counts in the summary,
// and every bad model or option ends with exit status 2 and a message naming the file and the
// problem.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "basso/core/heightmap_io.h"
#include "e2e/cli_process.h"
#include "support/mesh_fixtures.h"
#include "support/temp_dir.h"

namespace basso {
namespace {

e2e::CliResult basso(const std::string& arguments) { return e2e::run_basso_line(arguments); }
constexpr auto expect_failure = e2e::expect_cli_failure;

TEST(MeshCli, ModelBecomesHeightmapStlAndPreview) {
  test::TempDir dir;
  const Mesh model = test::bumpy_sphere(96, 48, 0.02, 8);
  const std::string input = dir.write("ball.stl", test::stl_binary(model)).string();
  const std::string prefix = dir.file("out/ball");
  const auto run = basso("relief " + input + " -o " + prefix +
                         " --width-mm 40 --pitch-mm 0.25 --depth-mm 2 --stl --preview");
  ASSERT_EQ(run.exit_status, 0) << run.output;
  for (const char* suffix : {".png", ".json", ".stl", "-preview.png"})
    EXPECT_NE(run.output.find(prefix + suffix), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("model: " + std::to_string(model.triangles.size()) + " triangles"),
            std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("0 boundary loops, 0 non-manifold edges"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("relief 40.00 x 40.00 mm, depth 2.000 mm"), std::string::npos)
      << run.output;
  auto field = load_heightmap(prefix + ".png");
  ASSERT_TRUE(field) << field.error().to_string();
  EXPECT_EQ(field->cols, 161);
  EXPECT_NEAR(height_range(*field).min, -2.0, 1e-4);
  EXPECT_NEAR(height_range(*field).max, 0.0, 1e-4);

  const auto high = basso("relief " + input + " -o " + dir.file("high") +
                          " --kind high --view 30,60 --up +z --width-mm 20");
  ASSERT_EQ(high.exit_status, 0) << high.output;
  const auto side = basso("relief " + input + " -o " + dir.file("side") +
                          " --view -x --method gradient --width-mm 20");
  ASSERT_EQ(side.exit_status, 0) << side.output;
}

TEST(MeshCli, MeshInfoPrintsTheReport) {
  test::TempDir dir;
  Mesh open = test::box({0, 0, 0}, {1, 1, 1});
  open.triangles.erase(open.triangles.begin(), open.triangles.begin() + 2);
  const std::string input = dir.write("open.obj", test::obj_text(open)).string();
  const auto run = basso("mesh-info " + input);
  ASSERT_EQ(run.exit_status, 0) << run.output;
  for (const char* line : {"triangles: 10\n", "vertices: 8\n", "boundary edges: 4\n",
                           "boundary loops: 1\n", "non-manifold edges: 0\n", "closed: no\n"})
    EXPECT_NE(run.output.find(line), std::string::npos) << line << " in\n" << run.output;
  const auto repaired = basso("mesh-info " + input + " --repair");
  ASSERT_EQ(repaired.exit_status, 0) << repaired.output;
  EXPECT_NE(repaired.output.find("holes filled: 1"), std::string::npos) << repaired.output;
  const std::string after = repaired.output.substr(repaired.output.find("after repair:"));
  EXPECT_NE(after.find("triangles: 12\n"), std::string::npos) << after;
  EXPECT_NE(after.find("closed: yes\n"), std::string::npos) << after;
}

TEST(MeshCli, EveryBadModelAndOptionIsRefused) {
  test::TempDir dir;
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  std::string huge(84 + 50, '\0');
  const std::uint32_t billions = 4'000'000'000u;
  std::memcpy(huge.data() + 80, &billions, 4);
  Mesh nan = test::icosphere(1);
  nan.vertices[2][0] = NAN;
  const std::pair<std::string, std::string> bad[] = {
      {dir.write("empty.stl", "").string(), "no triangles"},
      {dir.write("zero.obj", v + "f 0 1 2\n").string(), "face index 0"},
      {dir.write("range.obj", v + "f 1 2 4\n").string(), "out of range"},
      {dir.write("huge.stl", huge).string(), "truncated binary STL"},
      {dir.write("huge.off", "OFF\n4000000000 4000000000 0\n").string(), "more than the file"},
      {dir.write("nan.stl", test::stl_binary(nan)).string(), "NaN or infinite"},
      {dir.write("line.obj", "v 0 0 0\nv 1 1 1\nv 2 2 2\nf 1 2 3\n").string(), "zero area"},
      {dir.file("missing.ply"), "no such file"}};
  for (const auto& [path, fragment] : bad) {
    SCOPED_TRACE(path);
    const auto relief = basso("relief " + path + " -o " + dir.file("x"));
    expect_failure(relief, 2, fragment);
    EXPECT_NE(relief.output.find(path), std::string::npos) << relief.output;
    expect_failure(basso("mesh-info " + path), 2, fragment);
  }
  const std::string ball = dir.write("ball.obj", test::obj_text(test::icosphere(2))).string();
  const std::string plate =
      dir.write("plate.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n").string();
  expect_failure(basso("relief " + plate + " -o " + dir.file("p") + " --view +x"), 2,
                 "the view sees nothing");
  expect_failure(basso("relief " + ball + " -o " + dir.file("b") + " --lambda -1"), 2, "--lambda");
  expect_failure(basso("relief " + ball + " -o " + dir.file("b") + " --kind deep"), 2, "--kind");
  expect_failure(basso("relief " + ball + " -o " + dir.file("b") + " --view sideways"), 2,
                 "not a direction");
  expect_failure(basso("relief " + ball + " -o " + dir.file("b") + " --up +z"), 2, "parallel");
  expect_failure(basso("relief " + ball + " -o " + dir.file("b") + " --beta 0"), 2, "--beta");
  expect_failure(basso("relief " + ball + " -o " + dir.file("b") + " --max-triangles 10"), 2,
                 "over the limit");
  expect_failure(basso("mesh-info " + ball + " --weld-tolerance 1"), 2, "--weld-tolerance");
}

}  // namespace
}  // namespace basso
