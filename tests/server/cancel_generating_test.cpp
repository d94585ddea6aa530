// POST /api/jobs/{id}/cancel while a large image job is generating: the job is cancelled at
// once, the worker stops inside the library computation (the job's CancelToken reaches the
// relief, the toolpath planner and the CL rows), no program or dry-run artifact is written, and
// the single worker is free for the next job. States and artifacts are asserted, never times.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "server/daemon_fixture.h"

namespace basso::server {
namespace {

class CancelGenerating : public test::DaemonFixture {
 protected:
  // One worker: the next job can only become ready once the cancelled generation has returned.
  void SetUp() override { start(R"("workers": 1, "limits": {"max_megapixels": 64})"); }

  static std::string portrait_png() {
    std::ifstream in(BASSO_SOURCE_DIR "/examples/portrait.png", std::ios::binary);
    std::stringstream png;
    png << in.rdbuf();
    return png.str();
  }
};

TEST_F(CancelGenerating, CancelStopsTheWorkAndWritesNoProgram) {
  // ~9 M samples (150 mm at 0.05 mm) and 0.1 mm raster passes with a 3.175 mm ball: seconds of
  // work in a release build, far more under the sanitizers — unless the cancel stops it.
  const std::string spec = R"({"dry_run": true, "bas_relief": {"width_mm": 150, "pitch_mm": 0.05},
      "operations": [{"strategy": "raster-xy", "tool": "ball3.175", "stepover_mm": 0.1}]})";
  auto r = submit(portrait_png(), "image/png", "portrait.png", spec);
  ASSERT_EQ(r.status, 201) << r.body;
  const std::int64_t id = json_of(r)["id"];
  const std::string job = "/api/jobs/" + std::to_string(id);
  ASSERT_EQ(wait_leaves(id, "queued")["state"], "generating");

  auto c = call("POST", job + "/cancel");
  EXPECT_EQ(c.status, 200) << c.body;
  EXPECT_EQ(json_of(c)["state"], "cancelled");
  EXPECT_EQ(json_of(c)["error"]["code"], "cancelled") << c.body;

  // The one worker takes the next job only after the cancelled generation has returned.
  auto next = submit(test::square_program(), "text/x-gcode", "a.nc", R"({"dry_run": true})");
  ASSERT_EQ(next.status, 201) << next.body;
  EXPECT_EQ(wait_state(json_of(next)["id"], "ready")["state"], "ready");

  const auto after = json_of(call("GET", job));
  EXPECT_EQ(after["state"], "cancelled");
  EXPECT_EQ(after["lines_total"], 0) << after.dump();
  for (const char* f : {"program.nc", "carved.png", "error-map.png", "report.json"})
    EXPECT_EQ(call("GET", job + "/files/" + f).status, 404) << f;
  auto ts = json_of(call("GET", job + "/transitions"))["transitions"];
  ASSERT_FALSE(ts.empty());
  EXPECT_EQ(ts.back()["to"], "cancelled");
  for (const auto& t : ts) EXPECT_NE(t["to"], "ready") << t.dump();
}

TEST_F(CancelGenerating, ACancelledJobCanBeRetriedAndGenerates) {
  // The token is per generation: a retry after a cancel runs to the end with a fresh one.
  const std::string spec = R"({"dry_run": true, "bas_relief": {"width_mm": 30, "pitch_mm": 0.2},
      "operations": [{"strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 1.0}]})";
  auto r = submit(portrait_png(), "image/png", "portrait.png", spec);
  ASSERT_EQ(r.status, 201) << r.body;
  const std::int64_t id = json_of(r)["id"];
  const std::string job = "/api/jobs/" + std::to_string(id);
  auto c = call("POST", job + "/cancel");  // queued or generating: either way cancelled
  ASSERT_EQ(c.status, 200) << c.body;
  auto retried = call("POST", job + "/retry");
  ASSERT_EQ(retried.status, 200) << retried.body;
  const auto j = wait_state(id, "ready");
  EXPECT_EQ(j["state"], "ready") << j.dump();
  EXPECT_EQ(call("GET", job + "/files/program.nc").status, 200);
}

}  // namespace
}  // namespace basso::server
