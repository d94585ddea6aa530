#include "basso/server/config.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "server/test_util.h"

namespace basso::server {
namespace {

using test::TempDir;

const char* router_json = R"({"name": "router1", "transport": {"kind": "sim", "sim_speedup": 50},
  "dialect": "grbl", "travel": {"x_mm": 400, "y_mm": 300, "z_mm": 80}, "auto_start": true})";

TEST(Config, ParsesDefaultsAndResolvesPathsAgainstTheConfigDirectory) {
  TempDir dir;
  dir.write("bassod-machines/router1.json", router_json);
  auto c = parse_config(R"({"listen": "127.0.0.1:9090", "workers": 3})", dir.path(), "bassod.json");
  ASSERT_TRUE(c) << c.error().to_string();
  EXPECT_EQ(c->listen_host, "127.0.0.1");
  EXPECT_EQ(c->listen_port, 9090);
  EXPECT_EQ(c->workers, 3);
  EXPECT_EQ(c->data_dir, dir.path() / "data");
  ASSERT_EQ(c->machines.size(), 1u);
  EXPECT_EQ(c->machines[0].name, "router1");
  EXPECT_EQ(c->machines[0].transport.kind, TransportKind::sim);
  EXPECT_DOUBLE_EQ(c->machines[0].transport.sim_speedup, 50);
  EXPECT_DOUBLE_EQ(c->machines[0].travel.x_mm, 400);
  EXPECT_TRUE(c->machines[0].auto_start);
  EXPECT_TRUE(c->is_loopback());
}

TEST(Config, ListsEveryProblemAtOnceWithFieldPaths) {
  TempDir dir;
  dir.write("bassod-machines/bad.json",
            R"({"name": "bad name", "transport": {"kind": "serial"}, "dialect": "fanuc"})");
  auto c =
      parse_config(R"({"listen": "nonsense:80", "workers": 0, "limits": {"max_upload_bytes": 5},
                            "colour": "blue", "tools_file": "missing.json"})",
                   dir.path(), "bassod.json");
  ASSERT_FALSE(c);
  auto has = [&](const std::string& field) {
    for (const auto& e : c.error().errors)
      if (e.field == field) return true;
    return false;
  };
  EXPECT_TRUE(has("listen"));
  EXPECT_TRUE(has("workers"));
  EXPECT_TRUE(has("limits.max_upload_bytes"));
  EXPECT_TRUE(has("colour"));
  EXPECT_TRUE(has("tools_file"));
  EXPECT_TRUE(has("name"));
  EXPECT_TRUE(has("transport.device"));
  EXPECT_TRUE(has("dialect"));
  EXPECT_GE(c.error().errors.size(), 8u);
}

TEST(Config, NonLoopbackBindWithoutTokenIsRefused) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "bassod-machines");
  ::unsetenv("BASSO_API_TOKEN");
  auto c = parse_config(R"({"listen": "0.0.0.0:8080"})", dir.path(), "bassod.json");
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().errors.at(0).field, "api_token");
  auto ok = parse_config(R"({"listen": "0.0.0.0:8080", "api_token": "0123456789abcdef0123"})",
                         dir.path(), "bassod.json");
  EXPECT_TRUE(ok);
  EXPECT_FALSE(ok->is_loopback());
}

TEST(Config, Ipv6ListenAndMalformedJson) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "bassod-machines");
  auto c = parse_config(R"({"listen": "[::1]:0"})", dir.path(), "x.json");
  ASSERT_TRUE(c) << c.error().to_string();
  EXPECT_EQ(c->listen_host, "::1");
  EXPECT_EQ(c->listen_port, 0);
  EXPECT_TRUE(c->is_loopback());
  auto bad = parse_config("{\"listen\": ", dir.path(), "x.json");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().errors.at(0).code, ErrorCode::parse_error);
}

TEST(Config, DuplicateMachineNamesAndUnknownProfile) {
  TempDir dir;
  dir.write("bassod-machines/a.json", R"({"name": "m", "time_profile": "nope"})");
  dir.write("bassod-machines/b.json", R"({"name": "m"})");
  auto c = parse_config("{}", dir.path(), "x.json");
  ASSERT_FALSE(c);
  std::string all = c.error().to_string();
  EXPECT_NE(all.find("defined twice"), std::string::npos) << all;
  EXPECT_NE(all.find("no profile 'nope'"), std::string::npos) << all;
}

TEST(Config, TheShippedDefaultConfigLoads) {
  auto c = load_config(BASSO_SOURCE_DIR "/config/bassod.json");
  ASSERT_TRUE(c) << c.error().to_string();
  EXPECT_EQ(c->listen_host, "127.0.0.1");
  EXPECT_EQ(c->listen_port, 8080);
  EXPECT_FALSE(c->machines.empty());
}

}  // namespace
}  // namespace basso::server
