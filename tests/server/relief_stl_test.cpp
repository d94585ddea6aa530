// relief.stl is an on-demand artifact (issue #13): generation writes relief.png + relief.json
// only; the first GET makes the STL from them (byte for byte what write_stl makes of the loaded
// heightmap), later GETs serve the cached file with the same ETag.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "basso/core/heightmap_io.h"
#include "basso/core/stl_export.h"
#include "basso/server/pipeline.h"
#include "server/daemon_fixture.h"
#include "support/temp_dir.h"

namespace basso::server {
namespace {

using test::DaemonFixture;
namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class ReliefStl : public DaemonFixture {
 protected:
  void SetUp() override { start(); }
};

TEST_F(ReliefStl, WrittenOnTheFirstGetThenCachedWithItsETag) {
  const std::string png = read_all(BASSO_SOURCE_DIR "/examples/emblem.png");
  const std::string spec = R"({"dry_run": true,
    "bas_relief": {"width_mm": 24, "pitch_mm": 0.4, "depth_mm": 2},
    "operations": [{"strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 1.5}]})";
  auto r = submit(png, "image/png", "emblem.png", spec);
  ASSERT_EQ(r.status, 201) << r.body;
  const std::int64_t id = json_of(r)["id"];
  auto ready = wait_state(id, "ready");
  ASSERT_EQ(ready["state"], "ready") << ready.dump();
  const fs::path job_dir = dir.path() / "data/jobs" / std::to_string(id);
  ASSERT_TRUE(fs::exists(job_dir / "relief.png"));
  EXPECT_FALSE(fs::exists(job_dir / "relief.stl"));  // not before it is asked for

  const std::string url = "/api/jobs/" + std::to_string(id) + "/files/relief.stl";
  auto first = call("GET", url);
  ASSERT_EQ(first.status, 200) << first.body;
  EXPECT_EQ(first.header("content-type"), "model/stl");
  const std::string etag = first.header("etag");
  ASSERT_FALSE(etag.empty());
  // The same bytes as the STL of the heightmap the job wrote.
  auto relief = load_heightmap((job_dir / "relief.png").string());
  ASSERT_TRUE(relief);
  test::TempDir tmp;
  ASSERT_TRUE(write_stl(*relief, (tmp.path() / "expected.stl").string()));
  EXPECT_EQ(first.body, read_all(tmp.path() / "expected.stl"));
  for (const auto& e : fs::directory_iterator(job_dir))  // no temporary left behind
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();

  auto second = call("GET", url);
  EXPECT_EQ(second.status, 200);
  EXPECT_EQ(second.header("etag"), etag);
  auto cached = client->request("GET", url, "", "", {{"If-None-Match", etag}});
  ASSERT_TRUE(cached);
  EXPECT_EQ(cached->status, 304);
}

TEST_F(ReliefStl, NoReliefNoStl) {
  auto r = submit(test::square_program(), "text/x-gcode", "square.nc", R"({"dry_run": true})");
  ASSERT_EQ(r.status, 201);
  const std::int64_t id = json_of(r)["id"];
  ASSERT_EQ(wait_state(id, "ready")["state"], "ready");
  auto stl = call("GET", "/api/jobs/" + std::to_string(id) + "/files/relief.stl");
  EXPECT_EQ(stl.status, 404);
  EXPECT_NE(stl.body.find("relief.stl"), std::string::npos) << stl.body;
}

TEST(ReliefStlFiles, MissingOrBrokenReliefIsAClearError) {
  test::TempDir tmp;
  auto none = make_relief_stl(tmp.path());
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().code, ErrorCode::file_not_found);
  {
    std::ofstream(tmp.path() / "relief.png") << "not a png";
    std::ofstream(tmp.path() / "relief.json") << "{}";
  }
  auto broken = make_relief_stl(tmp.path());
  ASSERT_FALSE(broken);
  EXPECT_NE(broken.error().code, ErrorCode::file_not_found);
  EXPECT_FALSE(fs::exists(tmp.path() / "relief.stl"));
}

}  // namespace
}  // namespace basso::server
