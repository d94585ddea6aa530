// SSE ids and Last-Event-ID on one node (SQLite, docs/api.md "Ids and reconnects"): a client
// that reconnects with the id of the last event it saw gets exactly the events after it, once,
// then the live ones; a header that is not a number starts a fresh stream.
#include <gtest/gtest.h>

#include "e2e/sse_reader.h"
#include "server/daemon_fixture.h"

namespace basso::server {
namespace {

using e2e::SseEvent;
using e2e::SseReader;
using test::DaemonFixture;

class SseResume : public DaemonFixture {
 protected:
  void SetUp() override { start(); }
  // Events of one dry run from submit to ready, as a stream opened before it saw them.
  std::vector<SseEvent> one_dry_run() {
    SseReader sse(daemon->port());
    EXPECT_TRUE(sse.ok());
    auto created = submit(test::square_program(), "text/x-gcode", "a.nc", R"({"dry_run": true})");
    EXPECT_EQ(created.status, 201);
    const auto id = json_of(created)["id"];
    EXPECT_TRUE(sse.read_until(
        [&](const std::vector<SseEvent>& ev) {
          for (const auto& e : ev)
            if (e.type == "job" && nlohmann::json::parse(e.data)["id"] == id &&
                nlohmann::json::parse(e.data)["state"] == "ready")
              return true;
          return false;
        },
        std::chrono::seconds(30)));
    return sse.events();
  }
};

std::vector<std::uint64_t> ids(const std::vector<SseEvent>& events) {
  std::vector<std::uint64_t> out;
  out.reserve(events.size());
  for (const auto& e : events) out.push_back(e.id);
  return out;
}

TEST_F(SseResume, ReconnectWithLastEventIdGetsExactlyWhatItMissedThenLiveEvents) {
  const auto seen = one_dry_run();
  ASSERT_GE(seen.size(), 3u);
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_EQ(seen[i].id, seen[i - 1].id + 1);
  const auto last = seen[0].id;  // the client saw only the first event
  SseReader again(daemon->port(), last);
  ASSERT_TRUE(again.ok());
  ASSERT_TRUE(again.read_until([&](const auto& ev) { return ev.size() >= seen.size() - 1; },
                               std::chrono::seconds(10)));
  const std::vector<SseEvent> missed(seen.begin() + 1, seen.end());
  EXPECT_EQ(ids(again.events()), ids(missed));
  for (std::size_t i = 0; i < missed.size(); ++i) EXPECT_EQ(again.events()[i].data, missed[i].data);
  // Then the live events, numbered on.
  auto created = submit(test::square_program(), "text/x-gcode", "b.nc", R"({"dry_run": true})");
  ASSERT_EQ(created.status, 201);
  ASSERT_TRUE(again.read_until([&](const auto& ev) { return ev.size() > missed.size(); },
                               std::chrono::seconds(10)));
  EXPECT_EQ(again.events()[missed.size()].id, seen.back().id + 1);
}

TEST_F(SseResume, AStreamUpToDateOrWithABadHeaderReplaysNothing) {
  const auto seen = one_dry_run();
  ASSERT_FALSE(seen.empty());
  SseReader current(daemon->port(), seen.back().id);
  SseReader fresh(daemon->port(), std::string("not-a-number"));
  ASSERT_TRUE(current.ok() && fresh.ok());
  auto created = submit(test::square_program(), "text/x-gcode", "c.nc", R"({"dry_run": true})");
  ASSERT_EQ(created.status, 201);
  for (auto* s : {&current, &fresh}) {
    ASSERT_TRUE(
        s->read_until([](const auto& ev) { return !ev.empty(); }, std::chrono::seconds(10)));
    EXPECT_EQ(s->events().front().id, seen.back().id + 1);  // nothing old, nothing twice
  }
}

}  // namespace
}  // namespace basso::server
