// Api (routing and handlers, http_api.h) called directly — no socket, no Beast, no sleeps — over a
// real JobManager (manager_fixture.h): status codes and error bodies, the nesting limit, and
// actions answered from the job's state.
#include <nlohmann/json.hpp>

#include "http_api.h"
#include "server/manager_fixture.h"

namespace basso::server {
namespace {

using nlohmann::json;

class ApiUnit : public test::JobManagerTest {
 protected:
  void SetUp() override {
    JobManagerTest::SetUp();
    api = std::make_unique<Api>(*jobs, bus, metrics);
  }
  ApiResponse handle(const std::string& method, const std::string& target,
                     const std::string& body = {}, const std::string& type = {}) {
    return api->handle(
        ApiRequest{.method = method, .target = target, .content_type = type, .body = body});
  }
  static json body(const ApiResponse& r) { return json::parse(r.body, nullptr, false); }

  EventBus bus;
  std::unique_ptr<Api> api;
};

TEST_F(ApiUnit, RoutesAndRefusalsAnswerWithTheDocumentedStatus) {
  const auto health = handle("GET", "/api/health");
  EXPECT_EQ(health.status, 200);
  EXPECT_EQ(body(health)["status"], "ok");
  const auto nowhere = handle("GET", "/api/nowhere");
  EXPECT_EQ(nowhere.status, 404);
  EXPECT_EQ(body(nowhere)["error"]["code"], "not_found");
  const auto wrong_method = handle("POST", "/api/health");
  EXPECT_EQ(wrong_method.status, 405);
  ASSERT_FALSE(wrong_method.headers.empty());
  EXPECT_EQ(wrong_method.headers[0], (std::pair<std::string, std::string>{"Allow", "GET"}));
  EXPECT_EQ(handle("GET", "/api/jobs/abc").status, 404);
  EXPECT_EQ(handle("POST", "/api/jobs/1/explode").status, 404);
  // Checked from the header alone, before any body is read.
  ApiRequest header_only{"POST", "/api/jobs", "text/plain", "", "", ""};
  auto refused = api->precheck(header_only, 10);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 415);
  header_only.content_type = "application/json";
  refused = api->precheck(header_only, config.limits.max_upload_bytes + 1);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 413);
  EXPECT_TRUE(refused->close);
}

TEST_F(ApiUnit, DeeplyNestedJsonBodyIs422WithFieldAndPosition) {
  const std::string deep =
      R"({"upload_id": )" + std::string(100000, '[') + std::string(100000, ']') + "}";
  const auto r = handle("POST", "/api/jobs", deep, "application/json");
  EXPECT_EQ(r.status, 422);
  const auto e = body(r)["error"];
  EXPECT_EQ(e["code"], "invalid_spec");
  EXPECT_EQ(e["field"], "body");
  EXPECT_EQ(e["line"], 1);
  EXPECT_EQ(e["column"], 14 + 64);  // the bracket that opens level 65
}

TEST_F(ApiUnit, DeleteAnswersFromTheStateAndPublishesTheDeletion) {
  const auto id = submit_program(test::square_program(1), /*dry_run=*/true);
  ASSERT_EQ(log.wait_state(id, JobState::ready)->state, JobState::ready);
  const std::string target = "/api/jobs/" + std::to_string(id);
  const auto pause = handle("POST", target + "/pause");
  EXPECT_EQ(pause.status, 409);
  EXPECT_NE(body(pause)["error"]["message"].get<std::string>().find("ready"), std::string::npos);
  const auto gone = handle("DELETE", target);
  EXPECT_EQ(gone.status, 204);
  EXPECT_EQ(handle("GET", target).status, 404);
  ASSERT_EQ(log.all<JobDeleted>().size(), 1u);
  EXPECT_EQ(log.all<JobDeleted>()[0].id, id);
}

}  // namespace
}  // namespace basso::server
