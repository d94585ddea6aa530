// Bad input over real HTTP: every refusal is the documented status with a JSON error body, and
// the server keeps serving.
#include "server/daemon_fixture.h"

namespace basso::server {
namespace {

using test::DaemonFixture;

class ApiErrors : public DaemonFixture {
 protected:
  void SetUp() override {
    start(R"("limits": {"max_upload_bytes": 65536, "max_megapixels": 1, "max_queued_jobs": 3})");
  }
  void expect_error(const HttpResponse& r, int status, const std::string& code) {
    EXPECT_EQ(r.status, status) << r.body;
    auto j = json_of(r);
    ASSERT_TRUE(j.is_object()) << r.body;
    EXPECT_EQ(j["error"]["code"], code) << r.body;
    EXPECT_FALSE(j["error"]["message"].get<std::string>().empty());
    EXPECT_EQ(call("GET", "/api/health").status, 200);  // still serving
  }
};

TEST_F(ApiErrors, OversizedUploadIs413BeforeTheBodyIsRead) {
  // Declare 10 MB and send only the header: the answer must come without the body.
  auto raw = client->raw(
      "POST /api/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: multipart/form-data; boundary=b\r\n"
      "Content-Length: 10000000\r\n\r\n");
  ASSERT_TRUE(raw) << raw.error().to_string();
  EXPECT_EQ(raw->rfind("HTTP/1.1 413", 0), 0u) << *raw;
  EXPECT_NE(raw->find("\"too_large\""), std::string::npos);
  // And a real oversized multipart upload through the client.
  expect_error(submit(std::string(70000, 'x'), "image/png", "big.png", "{}"), 413, "too_large");
}

TEST_F(ApiErrors, ChunkedUploadOverTheLimitIs413) {
  std::string chunk(40000, 'a');
  char size[16];
  std::snprintf(size, sizeof size, "%zx", chunk.size());
  std::string req =
      "POST /api/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: multipart/form-data; boundary=b\r\n"
      "Transfer-Encoding: chunked\r\n\r\n";
  req += std::string(size) + "\r\n" + chunk + "\r\n" + size + "\r\n" + chunk + "\r\n0\r\n\r\n";
  auto raw = client->raw(req);
  ASSERT_TRUE(raw);
  EXPECT_EQ(raw->rfind("HTTP/1.1 413", 0), 0u) << raw->substr(0, 200);
}

TEST_F(ApiErrors, WrongContentTypesAre415) {
  expect_error(call("POST", "/api/jobs", "hello", "text/plain"), 415, "unsupported_media_type");
  expect_error(submit("GIF89a....", "image/gif", "a.gif", "{\"machine\":\"router1\"}"), 415,
               "unsupported_media_type");
  expect_error(call("POST", "/api/uploads", "x", "application/zip"), 415, "unsupported_media_type");
}

TEST_F(ApiErrors, TruncatedMultipartIs400) {
  auto [body, type] =
      multipart_form({{"spec", "{}", "", ""}, {"file", "G0 X1\n", "a.nc", "text/x-gcode"}});
  expect_error(call("POST", "/api/jobs", body.substr(0, body.size() - 20), type), 400,
               "bad_format");
  expect_error(call("POST", "/api/jobs", body, "multipart/form-data"), 400,
               "bad_format");  // no boundary
}

TEST_F(ApiErrors, MalformedSpecIs400WithLineAndBadSpecIs422WithField) {
  auto r = submit("G0 X1\n", "text/x-gcode", "a.nc", "{\n  \"machine\": \"router1\",\n  oops\n}");
  expect_error(r, 400, "parse_error");
  EXPECT_EQ(json_of(r)["error"]["line"], 3);
  // One problem is answered as itself, with its field (several are listed in the message).
  const std::string operations = R"("operations": [{"strategy": "raster-x", "tool": "ball3.175"}])";
  auto bad =
      submit("\x89PNG\r\n\x1a\n", "image/png", "a.png",
             R"({"machine": "router1", )" + operations + R"(, "bas_relief": {"gamma": "high"}})");
  expect_error(bad, 422, "invalid_spec");
  EXPECT_EQ(json_of(bad)["error"]["field"], "bas_relief.gamma");
  struct Case {
    const char *option, *field, *code;  // wrong type: invalid_spec; out of range: invalid_argument
  };
  for (const Case& c :
       {Case{R"("tool_aware": 1)", "bas_relief.tool_aware", "invalid_spec"},
        Case{R"("scaling": "max")", "bas_relief.scaling", "invalid_spec"},
        Case{R"("tail_percent": 40)", "bas_relief.tail_percent", "invalid_argument"},
        Case{R"("tool_radius_mm": -1)", "bas_relief.tool_radius_mm", "invalid_argument"}}) {
    const auto& [option, field, code] = c;
    auto rejected = submit("\x89PNG\r\n\x1a\n", "image/png", "a.png",
                           std::string(R"({"machine": "router1", )") + operations +
                               R"(, "bas_relief": {)" + option + "}}");
    expect_error(rejected, 422, code);
    EXPECT_EQ(json_of(rejected)["error"]["field"], field) << option;
  }
  auto range =
      submit("G0 X1\n", "text/x-gcode", "a.nc", R"({"machine": "router1", "dry_run": "yes"})");
  expect_error(range, 422, "invalid_spec");
  EXPECT_EQ(json_of(range)["error"]["field"], "dry_run");
}

TEST_F(ApiErrors, UnknownMachineJobAndRoute) {
  auto r = submit("G0 X1\n", "text/x-gcode", "a.nc", R"({"machine": "nope"})");
  expect_error(r, 422, "invalid_spec");
  EXPECT_EQ(json_of(r)["error"]["field"], "machine");
  expect_error(call("GET", "/api/jobs/999"), 404, "not_found");
  expect_error(call("GET", "/api/jobs/abc"), 404, "not_found");
  expect_error(call("POST", "/api/jobs/999/start"), 404, "not_found");
  expect_error(call("GET", "/api/machines/nope"), 404, "not_found");
  expect_error(call("GET", "/api/nothing"), 404, "not_found");
  expect_error(call("PUT", "/api/jobs"), 405, "conflict");
}

TEST_F(ApiErrors, ImageOverTheMegapixelLimitIs413) {
  // A PNG header claiming 2000 x 2000 (4 MP > 1 MP limit): refused from the header alone.
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\x0dIHDR", 8) +
         std::string("\0\0\x07\xd0\0\0\x07\xd0\x08\0\0\0\0", 13) + "crc!";
  png += std::string("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  auto r = submit(
      png, "image/png", "huge.png",
      R"({"machine": "router1", "operations": [{"strategy": "raster-x", "tool": "ball3"}]})");
  expect_error(r, 413, "too_large");
}

TEST_F(ApiErrors, PathTraversalNamesNeverReachTheFileSystem) {
  auto job =
      submit(test::square_program(), "text/x-gcode", "../../../etc/passwd", R"({"dry_run": true})");
  ASSERT_EQ(job.status, 201) << job.body;
  const auto j = json_of(job);
  const std::string id = std::to_string(j["id"].get<int>());
  EXPECT_EQ(j["name"], "passwd");  // display name only; the stored file has a random name
  for (const char* name : {"..", "..%2f..%2fbasso.db", "%2e%2e", "program.nc%00", "basso.db",
                           "..%2F..%2Fetc%2Fpasswd"})
    expect_error(call("GET", "/api/jobs/" + id + "/files/" + name), 404, "not_found");
  expect_error(call("GET", "/api/jobs/" + id + "/files/../../basso.db"), 404, "not_found");
  for (const auto& e : std::filesystem::recursive_directory_iterator(config.data_dir))
    EXPECT_EQ(e.path().string().find("passwd"), std::string::npos) << e.path();
}

TEST_F(ApiErrors, ActionInTheWrongStateIs409WithTheReason) {
  auto job = submit(test::square_program(), "text/x-gcode", "a.nc", R"({"dry_run": true})");
  ASSERT_EQ(job.status, 201) << job.body;
  const std::string id = std::to_string(json_of(job)["id"].get<int>());
  wait_state(std::stoll(id), "ready");
  auto r = call("POST", "/api/jobs/" + id + "/pause");
  expect_error(r, 409, "conflict");
  EXPECT_NE(json_of(r)["error"]["message"].get<std::string>().find("only streaming"),
            std::string::npos);
  expect_error(call("POST", "/api/jobs/" + id + "/start"), 409,
               "conflict");  // dry runs stop at ready
  expect_error(call("POST", "/api/jobs/" + id + "/resume"), 409, "conflict");
  expect_error(call("POST", "/api/jobs/" + id + "/retry"), 409, "conflict");
  expect_error(
      call("POST", "/api/jobs/" + id + "/retry", "{\"from_line\": \"x\"}", "application/json"), 422,
      "invalid_argument");
  expect_error(call("POST", "/api/jobs/" + id + "/fly"), 404, "not_found");
}

TEST_F(ApiErrors, QueueLimitIs429) {
  int created = 0, refused = 0;
  for (int i = 0; i < 5; ++i) {
    auto r = submit(test::square_program(), "text/x-gcode", "a.nc", R"({"machine": "router1"})");
    if (r.status == 201) ++created;
    if (r.status == 429) ++refused;
  }
  EXPECT_EQ(created, 3);
  EXPECT_EQ(refused, 2);
}

}  // namespace
}  // namespace basso::server
