// The web page's server side over real HTTP: its files from the allow-list, the login and its
// session cookie, the Origin check, and the 3D data endpoints (with their binary formats).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "basso/server/grid_data.h"
#include "basso/server/session_auth.h"
#include "server/daemon_fixture.h"

namespace basso::server {
namespace {

using test::DaemonFixture;

template <class T>
T read_at(const std::string& bytes, std::size_t offset) {
  T v{};
  std::memcpy(&v, bytes.data() + offset, sizeof(T));
  return v;
}

class WebPage : public DaemonFixture {
 protected:
  HttpResponse get(const std::string& target,
                   std::vector<std::pair<std::string, std::string>> headers = {}) {
    auto r = client->request("GET", target, "", "", headers);
    EXPECT_TRUE(r) << r.error().to_string();
    return r ? *r : HttpResponse{};
  }
};

TEST_F(WebPage, ServesThePageFromTheAllowListOnly) {
  start();
  auto index = call("GET", "/");
  ASSERT_EQ(index.status, 200);
  EXPECT_EQ(index.header("content-type"), "text/html; charset=utf-8");
  EXPECT_NE(index.body.find("<script type=\"module\" src=\"/web/app.js\">"), std::string::npos);
  EXPECT_NE(index.header("content-security-policy").find("default-src 'self'"), std::string::npos);
  EXPECT_EQ(index.header("x-content-type-options"), "nosniff");
  auto three = call("GET", "/web/vendor/three.module.min.js");
  ASSERT_EQ(three.status, 200);
  EXPECT_EQ(three.header("content-type"), "text/javascript; charset=utf-8");
  EXPECT_GT(three.body.size(), 500000u);
  const std::string etag = three.header("etag");
  ASSERT_EQ(etag.size(), 18u);  // 16 hex digits, quoted
  EXPECT_EQ(get("/web/vendor/three.module.min.js", {{"If-None-Match", etag}}).status, 304);
  EXPECT_EQ(call("GET", "/web/presets.json").header("content-type"), "application/json");
  // Nothing outside the list, however the name is spelled.
  for (const char* bad : {"/web/", "/web/../CMakeLists.txt", "/web/%2e%2e/http_api.cpp",
                          "/web/vendor", "/web/app.js.bak", "/web//etc/passwd", "/index.htm"}) {
    auto r = call("GET", bad);
    EXPECT_EQ(r.status, 404) << bad;
  }
  auto post = call("POST", "/web/app.js", "x", "text/plain");
  EXPECT_EQ(post.status, 405);
  EXPECT_EQ(post.header("allow"), "GET");
}

TEST_F(WebPage, RefusesStateChangesFromAnotherOrigin) {
  start();
  auto created = submit(test::square_program(), "text/x-gcode", "a.nc", R"({"dry_run": true})");
  ASSERT_EQ(created.status, 201);
  const std::string id = std::to_string(json_of(created)["id"].get<int>());
  wait_state(std::stoi(id), "ready");
  auto refused =
      client->request("DELETE", "/api/jobs/" + id, "", "", {{"Origin", "http://evil.example"}});
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 403);
  EXPECT_NE(refused->body.find("cross-origin request refused"), std::string::npos);
  auto cross_site =
      client->request("DELETE", "/api/jobs/" + id, "", "", {{"Sec-Fetch-Site", "cross-site"}});
  EXPECT_EQ(cross_site->status, 403);
  EXPECT_EQ(call("GET", "/api/jobs/" + id).status, 200);  // reads are not state changes
  auto same = client->request("DELETE", "/api/jobs/" + id, "", "",
                              {{"Origin", "http://127.0.0.1:8080"}, {"Host", "127.0.0.1:8080"}});
  EXPECT_EQ(same->status, 204);
}

TEST_F(WebPage, LoginTradesTheTokenForAnHttpOnlySessionCookie) {
  const std::string token = "web-test-token-0123456789";
  start(R"("api_token": ")" + token + R"(")");
  HttpClient browser(ServerUrl{"127.0.0.1", daemon->port()}, "");
  auto page = browser.request("GET", "/");
  EXPECT_EQ(page->status, 200);  // the page itself is public: it asks for the login
  auto session = browser.request("GET", "/api/session");
  EXPECT_EQ(nlohmann::json::parse(session->body)["auth_required"], true);
  EXPECT_EQ(nlohmann::json::parse(session->body)["authenticated"], false);
  EXPECT_EQ(browser.request("GET", "/api/jobs")->status, 401);
  EXPECT_EQ(browser.request("GET", "/api/events")->status, 401);
  const std::vector<std::pair<std::string, std::string>> origin = {{"Origin", "http://127.0.0.1"}};
  auto wrong =
      browser.request("POST", "/api/login", R"({"token": "nope"})", "application/json", origin);
  EXPECT_EQ(wrong->status, 401);
  EXPECT_EQ(nlohmann::json::parse(wrong->body)["error"]["field"], "token");
  EXPECT_EQ(
      browser.request("POST", "/api/login", R"({"tok": 1})", "application/json", origin)->status,
      422);
  auto in = browser.request("POST", "/api/login", R"({"token": ")" + token + R"("})",
                            "application/json", origin);
  ASSERT_EQ(in->status, 200) << in->body;
  const std::string set_cookie = in->header("set-cookie");
  for (const char* part : {"HttpOnly", "SameSite=Strict", "Path=/", "Max-Age=43200"})
    EXPECT_NE(set_cookie.find(part), std::string::npos) << set_cookie;
  const std::string id =
      cookie_value(set_cookie.substr(0, set_cookie.find(';')), session_cookie_name);
  ASSERT_EQ(id.size(), 64u);
  const std::vector<std::pair<std::string, std::string>> cookie = {
      {"Cookie", "a=b; basso_session=" + id}};
  EXPECT_EQ(browser.request("GET", "/api/jobs", "", "", cookie)->status, 200);
  EXPECT_EQ(browser
                .request("GET", "/api/jobs", "", "",
                         {{"Cookie", "basso_session=" + std::string(64, 'a')}})
                ->status,
            401);
  // A state change on the cookie needs the page's Origin (a cookie alone could be a forgery).
  const std::string gcode = R"({"upload_id": "0000000000000000", "dry_run": true})";
  EXPECT_EQ(browser.request("POST", "/api/jobs", gcode, "application/json", cookie)->status, 403);
  auto with_origin = cookie;
  with_origin.emplace_back("Origin", "http://127.0.0.1");
  EXPECT_EQ(browser.request("POST", "/api/jobs", gcode, "application/json", with_origin)->status,
            422);
  auto out = browser.request("POST", "/api/logout", "", "", with_origin);
  EXPECT_EQ(out->status, 200);
  EXPECT_NE(out->header("set-cookie").find("Max-Age=0"), std::string::npos);
  EXPECT_EQ(browser.request("GET", "/api/jobs", "", "", cookie)->status, 401);
}

TEST_F(WebPage, ThreeDDataOfADryRun) {
  start();
  const std::string picture = BASSO_SOURCE_DIR "/examples/emblem.png";
  std::ifstream in(picture, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  auto created =
      submit(bytes.str(), "image/png", "emblem.png",
             R"({"dry_run": true, "bas_relief": {"width_mm": 20, "pitch_mm": 0.2, "depth_mm": 1},
                            "operations": [{"strategy": "raster-x", "tool": "ball3.175", "stepover_mm": 1}]})");
  ASSERT_EQ(created.status, 201) << created.body;
  const std::int64_t id = json_of(created)["id"];
  const std::string base = "/api/jobs/" + std::to_string(id) + "/3d/";
  ASSERT_EQ(wait_state(id, "ready")["state"], "ready");
  auto relief = call("GET", base + "relief?max=32");
  ASSERT_EQ(relief.status, 200) << relief.body;
  EXPECT_EQ(relief.header("content-type"), "application/octet-stream");
  ASSERT_GE(relief.body.size(), 48u);
  EXPECT_EQ(relief.body.substr(0, 4), "BGRD");
  const auto cols = read_at<std::uint32_t>(relief.body, 8),
             rows = read_at<std::uint32_t>(relief.body, 12);
  EXPECT_LE(std::max(cols, rows), 32u);
  EXPECT_GE(std::max(cols, rows), 16u);
  EXPECT_EQ(relief.body.size(), 48u + 4u * cols * rows);
  const float z_min = read_at<float>(relief.body, 32), z_max = read_at<float>(relief.body, 36);
  EXPECT_GE(z_min, -1.01f);
  EXPECT_LE(z_max, 0.01f);
  EXPECT_EQ(get(base + "relief?max=32", {{"If-None-Match", relief.header("etag")}}).status, 304);
  EXPECT_NE(call("GET", base + "relief?max=64").header("etag"), relief.header("etag"));
  auto carved = call("GET", base + "carved");
  ASSERT_EQ(carved.status, 200);
  EXPECT_EQ(carved.body.substr(0, 4), "BGRD");
  auto path = call("GET", base + "toolpath");
  ASSERT_EQ(path.status, 200);
  EXPECT_EQ(path.body.substr(0, 4), "BTPH");
  const auto n = read_at<std::uint32_t>(path.body, 8);
  EXPECT_GT(n, 10u);
  EXPECT_EQ(path.body.size(), 16u + 16u * n);
  // Validation: every parameter and name is checked.
  auto bad = call("GET", base + "relief?max=4");
  EXPECT_EQ(bad.status, 422);
  EXPECT_EQ(json_of(bad)["error"]["field"], "max");
  EXPECT_EQ(call("GET", base + "toolpath?max=abc").status, 422);
  EXPECT_EQ(call("GET", base + "mesh").status, 404);
  EXPECT_EQ(call("GET", "/api/jobs/999/3d/relief").status, 404);
  EXPECT_EQ(call("POST", base + "relief", "", "text/plain").status, 405);
}

TEST_F(WebPage, GcodeJobHasAToolpathButNoGrids) {
  start();
  auto created = submit(test::square_program(), "text/x-gcode", "a.nc", R"({"dry_run": true})");
  const std::int64_t id = json_of(created)["id"];
  wait_state(id, "ready");
  const std::string base = "/api/jobs/" + std::to_string(id) + "/3d/";
  auto relief = call("GET", base + "relief");
  EXPECT_EQ(relief.status, 404);
  EXPECT_NE(relief.body.find("G-code job has no relief"), std::string::npos);
  auto path = call("GET", base + "toolpath");
  ASSERT_EQ(path.status, 200);
  const auto n = read_at<std::uint32_t>(path.body, 8);
  // Every move of the square at two depths is a corner (G0 Z5 and G0 X0 Y0 both end at the
  // origin, 5 mm up: the second stays, it is where the cutting starts).
  ASSERT_EQ(n, 13u);
  const auto word = read_at<std::uint32_t>(path.body, 16 + 12);
  EXPECT_EQ(word >> 31, 1u);  // the first vertex is the G0 Z5 of line 4
  EXPECT_EQ(word & 0x7fffffffu, 4u);
}

TEST(GridData, DownsampleTakesBlockMeansAndMarksBackground) {
  Heightfield f(4, 6, 0.5, 0.0f);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 6; ++c) f.at(r, c) = static_cast<float>(-(r * 6 + c));
  f.mask.assign(24, 1);
  for (int r = 2; r < 4; ++r)
    for (int c = 4; c < 6; ++c) f.mask[f.index(r, c)] = 0;
  const GridData g = downsample(f, 3);  // step 2
  ASSERT_EQ(g.rows, 2);
  ASSERT_EQ(g.cols, 3);
  EXPECT_DOUBLE_EQ(g.pitch_x_mm, 1.0);
  EXPECT_DOUBLE_EQ(g.origin_x_mm, 0.25);
  EXPECT_FLOAT_EQ(g.z[0], -(0 + 1 + 6 + 7) / 4.0f);
  EXPECT_TRUE(std::isnan(g.z[5]));
  EXPECT_FLOAT_EQ(g.z_max_mm, g.z[0]);
  const std::string bytes = encode_grid(g);
  EXPECT_EQ(bytes.size(), 48u + 6u * 4u);
  EXPECT_EQ(read_at<std::uint32_t>(bytes, 40), 1u);  // has background
}

TEST(GridData, DecimationKeepsEveryVertexWithinTheTolerance) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<float> jitter(-0.01f, 0.01f);
  std::vector<PathVertex> path;
  for (int i = 0; i < 5000; ++i) {
    const float t = static_cast<float>(i) * 0.1f;
    path.push_back({t, std::sin(t * 0.05f) * 20 + jitter(rng), -1.0f,
                    static_cast<std::uint32_t>(i + 1), i % 700 == 0});
  }
  const double tolerance = 0.05;
  const auto out = decimate_polyline(path, tolerance, 1000000);
  ASSERT_LT(out.size(), path.size() / 4);
  EXPECT_EQ(out.front(), path.front());
  EXPECT_EQ(out.back(), path.back());
  // Every dropped vertex lies within the tolerance of the chord between its kept neighbours,
  // and the changes between rapid and cutting all survive.
  std::size_t k = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    while (k + 1 < out.size() && out[k + 1].line <= path[i].line) ++k;
    if (out[k].line == path[i].line || k + 1 >= out.size()) continue;
    const auto& a = out[k];
    const auto& b = out[k + 1];
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double t = std::clamp(
        ((path[i].x - a.x) * dx + (path[i].y - a.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    EXPECT_LE(std::hypot(a.x + t * dx - path[i].x, a.y + t * dy - path[i].y), tolerance + 1e-4)
        << i;
  }
  for (std::size_t i = 1; i < path.size(); ++i)
    if (path[i].rapid) {
      EXPECT_NE(std::find(out.begin(), out.end(), path[i]), out.end()) << i;
    }
  EXPECT_LE(decimate_polyline(path, tolerance, 100).size(), 100u);
}

TEST(SessionAuth, StoreCookiesAndOrigins) {
  SessionStore store(std::chrono::seconds(3600), 2);
  const std::string a = store.open(), b = store.open();
  EXPECT_NE(a, b);
  EXPECT_TRUE(store.valid(a) && store.valid(b));
  const std::string c = store.open();  // over max_sessions: the oldest goes
  EXPECT_FALSE(store.valid(a));
  EXPECT_TRUE(store.valid(c));
  store.close(c);
  EXPECT_FALSE(store.valid(c));
  SessionStore expired(std::chrono::seconds(-1));
  EXPECT_FALSE(expired.valid(expired.open()));
  EXPECT_EQ(cookie_value("x=1; basso_session=abc; y=2", "basso_session"), "abc");
  EXPECT_EQ(cookie_value("xbasso_session=abc", "basso_session"), "");
  EXPECT_TRUE(same_origin("http://127.0.0.1:8080", "", "127.0.0.1:8080", true));
  EXPECT_FALSE(same_origin("http://127.0.0.1:8081", "", "127.0.0.1:8080", false));
  EXPECT_FALSE(same_origin("null", "", "127.0.0.1:8080", false));
  EXPECT_TRUE(same_origin("", "same-origin", "h", true));
  EXPECT_FALSE(same_origin("", "same-site", "h", false));
  EXPECT_TRUE(same_origin("", "", "h", false));  // curl, basso's client
  EXPECT_FALSE(same_origin("", "", "h", true));  // a cookie alone is no proof
}

}  // namespace
}  // namespace basso::server
