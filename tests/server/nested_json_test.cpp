// Regression for issue #10, item 2: JSON nested 100,000 or 10^6 levels deep — in a multipart spec
// part, a JSON job body, or a retry body — is refused with 422 naming the part and where the limit
// was crossed; bassod keeps serving (it used to die of a stack overflow in the JSON dump).
#include "server/daemon_fixture.h"

namespace basso::server {
namespace {

using test::DaemonFixture;

std::string nested_arrays(std::size_t depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

class NestedJson : public DaemonFixture {
 protected:
  void SetUp() override { start(); }
  void expect_too_deep(const HttpResponse& r, const std::string& field) {
    EXPECT_EQ(r.status, 422) << r.body.substr(0, 300);
    auto j = json_of(r);
    ASSERT_TRUE(j.is_object()) << r.body.substr(0, 300);
    EXPECT_EQ(j["error"]["code"], "invalid_spec");
    EXPECT_EQ(j["error"]["field"], field);
    EXPECT_NE(j["error"]["message"].get<std::string>().find("deeper than 64 levels"),
              std::string::npos)
        << j.dump();
    EXPECT_EQ(call("GET", "/api/health").status, 200) << "bassod must keep serving";
  }
};

TEST_F(NestedJson, SpecPartHundredThousandAndMillionLevelsDeepIs422) {
  for (std::size_t depth : {std::size_t{100000}, std::size_t{1000000}}) {
    const std::string prefix = R"({"machine": "router1", "x": )";
    auto r = submit("G0 X1\n", "text/x-gcode", "a.nc", prefix + nested_arrays(depth) + "}");
    expect_too_deep(r, "spec");
    // Level 65 is the 64th '[' (the object is level 1).
    EXPECT_EQ(json_of(r)["error"]["line"], 1);
    EXPECT_EQ(json_of(r)["error"]["column"], static_cast<int>(prefix.size()) + 64);
  }
  EXPECT_EQ(json_of(call("GET", "/api/jobs"))["jobs"].size(), 0u) << "nothing was created";
}

TEST_F(NestedJson, JsonBodyAndRetryBodyAreLimitedToo) {
  expect_too_deep(call("POST", "/api/jobs", R"({"upload_id": )" + nested_arrays(100000) + "}",
                       "application/json"),
                  "body");
  auto created = submit("G0 X1\n", "text/x-gcode", "a.nc", R"({"dry_run": true})");
  ASSERT_EQ(created.status, 201);
  const std::int64_t id = json_of(created)["id"];
  expect_too_deep(call("POST", "/api/jobs/" + std::to_string(id) + "/retry", nested_arrays(100000),
                       "application/json"),
                  "body");
}

TEST_F(NestedJson, SixtyFourLevelsAndBracketsInStringsAreFine) {
  // 64 levels is the limit itself: accepted (a G-code job ignores the extra key).
  auto deep_ok = submit("G0 X1\n", "text/x-gcode", "a.nc",
                        R"({"dry_run": true, "name": "[[[[", "x": )" + nested_arrays(63) + "}");
  EXPECT_EQ(deep_ok.status, 201) << deep_ok.body;
  auto one_more = submit("G0 X1\n", "text/x-gcode", "a.nc",
                         R"({"dry_run": true, "x": )" + nested_arrays(64) + "}");
  EXPECT_EQ(one_more.status, 422) << one_more.body;
  auto fine = submit("G0 X1\n", "text/x-gcode", "a.nc",
                     R"({"dry_run": true, "name": ")" + std::string(200, '[') + R"(\" {{"})");
  EXPECT_EQ(fine.status, 201) << fine.body.substr(0, 300);
}

}  // namespace
}  // namespace basso::server
