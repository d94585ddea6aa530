// Issue 18 item 7 over a real loopback socket: client mistakes are 4xx with the field, never 500
// `internal`; requests Beast cannot parse get a status and a JSON error body, then the connection
// closes — and the server keeps serving.
#include "server/daemon_fixture.h"

namespace basso::server {
namespace {

using test::DaemonFixture;

class HttpMalformed : public DaemonFixture {
 protected:
  void SetUp() override { start(); }
  // The raw answer's status and its JSON error body.
  void expect_raw_error(const std::string& request, int status, const std::string& code) {
    auto raw = client->raw(request);
    ASSERT_TRUE(raw) << raw.error().to_string();
    EXPECT_EQ(raw->rfind("HTTP/1.1 " + std::to_string(status), 0), 0u) << raw->substr(0, 300);
    auto body = raw->find("\r\n\r\n");
    ASSERT_NE(body, std::string::npos) << *raw;
    auto j = nlohmann::json::parse(raw->substr(body + 4), nullptr, false);
    ASSERT_TRUE(j.is_object()) << raw->substr(body + 4);
    EXPECT_EQ(j["error"]["code"], code);
    EXPECT_NE(raw->find("Connection: close"), std::string::npos) << raw->substr(0, 300);
    EXPECT_EQ(call("GET", "/api/health").status, 200);  // still serving
  }
};

TEST_F(HttpMalformed, NumberOutOfRangeIs422WithTheField) {
  auto r = submit("G0 X1\n", "text/x-gcode", "a.nc",
                  R"({"machine": "router1", "bas_relief": {"gamma": 1e400}})");
  EXPECT_EQ(r.status, 422) << r.body;
  auto j = json_of(r);
  EXPECT_EQ(j["error"]["code"], "invalid_spec");
  EXPECT_EQ(j["error"]["field"], "bas_relief.gamma");
  auto in_array =
      call("POST", "/api/jobs",
           R"({"upload_id": "x", "spec": {"operations": [{}, {"stepover_mm": -1e999}]}})",
           "application/json");
  EXPECT_EQ(in_array.status, 422) << in_array.body;
  EXPECT_EQ(json_of(in_array)["error"]["field"], "spec.operations[1].stepover_mm");
}

TEST_F(HttpMalformed, InvalidUtf8InTheSpecIs4xxWithValidJson) {
  auto r = submit("G0 X1\n", "text/x-gcode", "a.nc",
                  "{\"machine\": \"router1\", \"name\": \"\xff\xfe\"}");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(json_of(r)["error"]["code"], "parse_error") << r.body;  // the body is valid JSON
  auto [body, type] = multipart_form({{"spec", "{}", "", "application/json"},
                                      {"name", "caf\xc3", "", ""},
                                      {"file", "G0 X1\n", "a.nc", "text/x-gcode"}});
  auto field = call("POST", "/api/jobs", body, type);
  EXPECT_EQ(field.status, 422) << field.body;
  EXPECT_EQ(json_of(field)["error"]["field"], "name");
  // A file name that is not UTF-8 becomes a readable job name.
  auto named = submit("G0 X1\n", "text/x-gcode", "\xff.nc", R"({"machine": "router1"})");
  EXPECT_EQ(named.status, 201) << named.body;
  EXPECT_EQ(call("GET", "/api/health").status, 200);
}

TEST_F(HttpMalformed, HeaderOver16KBIs431) {
  expect_raw_error(
      "GET /api/health HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(20000, 'a') + "\r\n\r\n", 431,
      "too_large");
}

TEST_F(HttpMalformed, BadContentLengthIs400) {
  expect_raw_error(
      "POST /api/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: "
      "12abc\r\n\r\n{}",
      400, "parse_error");
}

TEST_F(HttpMalformed, BadChunkSizeIs400) {
  expect_raw_error(
      "POST /api/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
      "Transfer-Encoding: chunked\r\n\r\nzz\r\n{}\r\n0\r\n\r\n",
      400, "parse_error");
}

TEST_F(HttpMalformed, GarbageRequestLineIs400) {
  expect_raw_error("GET\x01 / HTTP/1.1\r\n\r\n", 400, "parse_error");
}

}  // namespace
}  // namespace basso::server
