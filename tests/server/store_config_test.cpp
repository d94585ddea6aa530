// The "store" and "node_name" keys of config/bassod.json (config.h, docs/scale-out.md).
#include <gtest/gtest.h>

#include "basso/server/config.h"
#include "server/test_util.h"

namespace basso::server {
namespace {

using test::TempDir;

bool has_error(const ConfigErrors& e, const std::string& field, const std::string& words) {
  for (const auto& err : e.errors)
    if (err.field == field && err.message.find(words) != std::string::npos) return true;
  return false;
}

TEST(StoreConfig, SqliteIsTheDefaultAndTheNodeIsNamedAfterTheHost) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "bassod-machines");
  auto c = parse_config("{}", dir.path(), "bassod.json");
  ASSERT_TRUE(c) << c.error().to_string();
  EXPECT_EQ(c->store.kind, StoreKind::sqlite);
  EXPECT_TRUE(c->store.url.empty());
  EXPECT_FALSE(c->node_name.empty());
  for (char ch : c->node_name)
    EXPECT_TRUE(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_');
}

TEST(StoreConfig, PostgresWithUrlNodeAndLease) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "bassod-machines");
  auto c = parse_config(R"({"node_name": "shop-pc-2", "store": {"kind": "postgres",
      "url": "postgresql://basso@db.local:5432/basso", "lease_ms": 5000}})",
                        dir.path(), "bassod.json");
  ASSERT_TRUE(c) << c.error().to_string();
  EXPECT_EQ(c->store.kind, StoreKind::postgres);
  EXPECT_EQ(c->store.url, "postgresql://basso@db.local:5432/basso");
  EXPECT_EQ(c->store.lease_ms, 5000);
  EXPECT_EQ(c->node_name, "shop-pc-2");
}

TEST(StoreConfig, RejectsBadStoreKeysNamingEachField) {
  TempDir dir;
  auto c = parse_config(R"({"node_name": "no spaces", "store": {"kind": "mysql", "colour": 1}})",
                        dir.path(), "bassod.json");
  ASSERT_FALSE(c);
  EXPECT_TRUE(has_error(c.error(), "node_name", "[A-Za-z0-9_-]")) << c.error().to_string();
  EXPECT_TRUE(has_error(c.error(), "store.kind", "'mysql' is not")) << c.error().to_string();
  EXPECT_TRUE(has_error(c.error(), "store.colour", "is not a known field"))
      << c.error().to_string();

  auto no_url =
      parse_config(R"({"store": {"kind": "postgres", "lease_ms": 10, "dead_after_leases": 1,
        "command_wait_ms": -5}})",
                   dir.path(), "bassod.json");
  ASSERT_FALSE(no_url);
  EXPECT_TRUE(has_error(no_url.error(), "store.url", "is required")) << no_url.error().to_string();
  EXPECT_TRUE(has_error(no_url.error(), "store.lease_ms", "500..3600000"))
      << no_url.error().to_string();
  EXPECT_TRUE(has_error(no_url.error(), "store.dead_after_leases", "2..100"))
      << no_url.error().to_string();
  EXPECT_TRUE(has_error(no_url.error(), "store.command_wait_ms", "0..30000"))
      << no_url.error().to_string();

  auto bad_url = parse_config(R"({"store": {"kind": "postgres", "url": "mysql://x"}})", dir.path(),
                              "bassod.json");
  ASSERT_FALSE(bad_url);
  EXPECT_TRUE(has_error(bad_url.error(), "store.url", "postgresql:// URI"));

  auto stray = parse_config(R"({"store": {"url": "postgresql://x/y"}})", dir.path(), "bassod.json");
  ASSERT_FALSE(stray);
  EXPECT_TRUE(has_error(stray.error(), "store.url", "only applies"));

  auto not_object = parse_config(R"({"store": "postgres"})", dir.path(), "bassod.json");
  ASSERT_FALSE(not_object);
  EXPECT_TRUE(has_error(not_object.error(), "store", "an object"));
}

}  // namespace
}  // namespace basso::server
