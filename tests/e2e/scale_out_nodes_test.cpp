// Several bassod processes on one PostgreSQL, beyond generation (docs/scale-out.md): events are
// numbered rows every node's SSE serves (a reconnect with Last-Event-ID to another node misses
// none and repeats none); operator actions sent to a node that does not own the machine reach
// the owner as commands; a node SIGKILLed while streaming leaves its job interrupted (found by
// its missing heartbeat) while the other node's stream goes on.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <set>

#include "e2e/scale_out_fixture.h"
#include "e2e/sse_reader.h"

namespace basso::e2e {
namespace {

using namespace std::chrono_literals;

// A simulated GRBL at 40x real time with no baud delay: square_moves_program streams a while.
constexpr const char* slow_machine = R"({"kind": "sim", "baud": 0, "sim_speedup": 40})";

json get(HttpClient& c, const std::string& target) {
  auto r = c.request("GET", target);
  EXPECT_TRUE(r && r->status == 200) << (r ? r->body : r.error().to_string());
  return r && r->status == 200 ? json::parse(r->body) : json::object();
}

// Polls GET /api/jobs/{id} until `done(job)` or 30 s; the job as last seen.
json wait_job(HttpClient& c, std::int64_t id, const std::function<bool(const json&)>& done) {
  json j;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < deadline) {
    j = get(c, "/api/jobs/" + std::to_string(id));
    if (done(j)) return j;
    std::this_thread::sleep_for(20ms);
  }
  return j;
}
json wait_state(HttpClient& c, std::int64_t id, const std::string& state) {
  return wait_job(c, id, [&](const json& j) { return j.value("state", "") == state; });
}

// The "job" events' states of job `id`.
std::vector<std::string> states_of(const std::vector<SseEvent>& events, std::int64_t id) {
  std::vector<std::string> out;
  for (const auto& e : events)
    if (e.type == "job") {
      auto j = json::parse(e.data);
      if (j["id"] == id) out.push_back(j["state"]);
    }
  return out;
}

bool all_ready(const std::vector<SseEvent>& events, const std::vector<std::int64_t>& ids) {
  for (auto id : ids) {
    auto s = states_of(events, id);
    if (std::find(s.begin(), s.end(), "ready") == s.end()) return false;
  }
  return true;
}

TEST_F(ScaleOut, SseOnOneNodeSeesAnotherNodesJobsAndResumesOnAnyNodeWithoutLossOrRepeat) {
  auto& a = node("a", 1);
  auto& b = node("b", 1);
  const int pa = a.start(), pb = b.start();
  ASSERT_GT(pa, 0) << a.log();
  ASSERT_GT(pb, 0) << b.log();
  HttpClient cb(ServerUrl{"127.0.0.1", pb});
  SseReader continuous(pa);
  ASSERT_TRUE(continuous.ok());
  std::vector<std::int64_t> ids;
  std::uint64_t last_seen = 0;
  std::vector<SseEvent> resumed;  // what the reconnecting client saw, before and after
  {
    SseReader first(pa);
    ASSERT_TRUE(first.ok());
    for (int i = 0; i < 5; ++i)
      ids.push_back(submit_job(cb, tiny_program(i), "text/x-gcode", R"({"dry_run": true})"));
    ASSERT_TRUE(first.read_until([](const auto& ev) { return ev.size() >= 3; }, 20s));
    resumed = first.events();
    last_seen = resumed.back().id;
  }  // disconnected; the work goes on
  for (int i = 5; i < 10; ++i)
    ids.push_back(submit_job(cb, tiny_program(i), "text/x-gcode", R"({"dry_run": true})"));
  ASSERT_TRUE(continuous.read_until([&](const auto& ev) { return all_ready(ev, ids); }, 30s))
      << "node a's stream did not see every job of node b ready\n"
      << a.log();
  SseReader second(pb, last_seen);  // the reconnect goes to the other node
  ASSERT_TRUE(second.ok());
  ASSERT_TRUE(second.read_until(
      [&](const auto& ev) {
        std::vector<SseEvent> all = resumed;
        all.insert(all.end(), ev.begin(), ev.end());
        return all_ready(all, ids);
      },
      30s));
  resumed.insert(resumed.end(), second.events().begin(), second.events().end());
  // None twice, none lost: the reconnecting client's ids are the continuous client's, in order.
  std::vector<std::uint64_t> got, want;
  for (const auto& e : resumed) got.push_back(e.id);
  for (const auto& e : continuous.events())
    if (e.id >= got.front() && e.id <= got.back()) want.push_back(e.id);
  EXPECT_EQ(got, want);
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
  EXPECT_EQ(std::set<std::uint64_t>(got.begin(), got.end()).size(), got.size());
  std::map<std::uint64_t, std::string> data;  // the same event has the same data on each node
  for (const auto& e : continuous.events()) data[e.id] = e.data;
  for (const auto& e : resumed) EXPECT_EQ(e.data, data[e.id]) << "event " << e.id;
  // Node a's stream saw the whole life of node b's jobs.
  for (auto id : ids) {
    auto s = states_of(continuous.events(), id);
    ASSERT_FALSE(s.empty()) << "job " << id;
    EXPECT_EQ(s.front(), "queued") << "job " << id;
    EXPECT_EQ(s.back(), "ready") << "job " << id;
  }
  for (auto* p : {&a, &b}) {
    p->signal(SIGINT);
    EXPECT_EQ(p->wait(), 0) << p->log();
  }
}

// lines_acked of the newest progress event of job `id`, after `count` more of them.
std::int64_t acked_after(SseReader& sse, std::int64_t id, int count) {
  std::size_t seen = 0;
  std::int64_t acked = -1;
  const std::size_t from = sse.events().size();
  sse.read_until(
      [&](const auto& ev) {
        for (std::size_t i = from + seen; i < ev.size(); ++i, ++seen)
          if (ev[i].type == "progress") {
            const json j = json::parse(ev[i].data);
            if (j["id"] == id) {
              acked = j["lines_acked"].get<std::int64_t>();
              if (--count <= 0) return true;
            }
          }
        return false;
      },
      20s);
  return count <= 0 ? acked : -1;
}

TEST_F(ScaleOut, ActionsSentToANodeThatDoesNotOwnTheMachineReachTheOwner) {
  auto& a = node("a", 1, slow_machine);
  auto& b = node("b", 1);
  const int pa = a.start(), pb = b.start();
  ASSERT_GT(pa, 0) << a.log();
  ASSERT_GT(pb, 0) << b.log();
  HttpClient ca(ServerUrl{"127.0.0.1", pa}), cb(ServerUrl{"127.0.0.1", pb});
  // Node b lists node a's machine with its owner.
  std::map<std::string, std::string> owners;
  const json machines = get(cb, "/api/machines");
  for (const auto& m : machines["machines"]) owners[m["name"]] = m["node"];
  EXPECT_EQ(owners, (std::map<std::string, std::string>{{"a-router", "a"}, {"b-router", "b"}}));

  // Submitted where the machine is (its node checks the program against it); acted on from b.
  const auto id = submit_job(ca, square_moves_program(2000), "text/x-gcode",
                             R"({"machine": "a-router", "name": "long"})");
  ASSERT_EQ(wait_state(cb, id, "waiting")["state"], "waiting");
  SseReader sse(pb);  // node b's stream shows node a's progress
  ASSERT_TRUE(sse.ok());
  const auto act = [&](const std::string& action) {
    auto r = cb.request("POST", "/api/jobs/" + std::to_string(id) + "/" + action, "{}",
                        "application/json");
    EXPECT_TRUE(r) << r.error().to_string();
    return r ? std::pair{r->status, json::parse(r->body)} : std::pair{0, json()};
  };
  auto [start_status, started] = act("start");
  ASSERT_EQ(start_status, 200) << started.dump();
  EXPECT_EQ(started["command"]["node"], "a");
  EXPECT_EQ(started["command"]["state"], "done");
  ASSERT_EQ(wait_state(cb, id, "streaming")["state"], "streaming") << a.log();
  ASSERT_GT(acked_after(sse, id, 2), 0);

  auto [pause_status, paused] = act("pause");
  ASSERT_EQ(pause_status, 200) << paused.dump();
  EXPECT_EQ(paused["state"], "paused");
  EXPECT_EQ(paused["command"]["node"], "a");
  // The owner held the machine: the acknowledged line stops moving (after what its planner
  // buffer still took).
  const auto held = acked_after(sse, id, 3);
  EXPECT_EQ(acked_after(sse, id, 4), held);
  EXPECT_GT(held, 0);
  EXPECT_EQ(act("pause").first, 409);  // refused before it is sent: the job is paused already

  auto [resume_status, resumed] = act("resume");
  ASSERT_EQ(resume_status, 200) << resumed.dump();
  EXPECT_EQ(resumed["state"], "streaming");
  EXPECT_GT(acked_after(sse, id, 6), held);

  auto [cancel_status, cancelled] = act("cancel");
  ASSERT_EQ(cancel_status, 200) << cancelled.dump();
  EXPECT_EQ(cancelled["state"], "cancelled");
  EXPECT_EQ(cancelled["error"]["code"], "cancelled");
  // The owner's runner let go of the job (abort: hold, stop, soft reset).
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < deadline &&
         !get(ca, "/api/machines/a-router")["current_job"].is_null())
    std::this_thread::sleep_for(20ms);
  EXPECT_TRUE(get(ca, "/api/machines/a-router")["current_job"].is_null());
  std::vector<std::string> reasons;
  for (const auto& t : inspect()->transitions(id)) reasons.push_back(t.to + ": " + t.reason);
  ASSERT_GE(reasons.size(), 6u);
  EXPECT_EQ(reasons[reasons.size() - 4], "streaming: operator started; streaming to a-router");
  EXPECT_EQ(reasons[reasons.size() - 3], "paused: operator paused (feed hold)");
  EXPECT_EQ(reasons[reasons.size() - 2], "streaming: operator resumed (cycle start)");
  EXPECT_EQ(reasons.back(), "cancelled: operator cancelled");
  for (auto* p : {&a, &b}) {
    p->signal(SIGINT);
    EXPECT_EQ(p->wait(), 0) << p->log();
  }
}

TEST_F(ScaleOut, AnActionTheOwnerNeverTakesUpIsRefusedAndNeverCarriedOutLater) {
  auto& a = node("a", 1, slow_machine);
  auto& b = node("b", 1);
  const int pa = a.start(), pb = b.start();
  ASSERT_GT(pa, 0) << a.log();
  ASSERT_GT(pb, 0) << b.log();
  HttpClient ca(ServerUrl{"127.0.0.1", pa}), cb(ServerUrl{"127.0.0.1", pb});
  const auto id = submit_job(ca, tiny_program(1), "text/x-gcode", R"({"machine": "a-router"})");
  ASSERT_EQ(wait_state(cb, id, "waiting")["state"], "waiting");
  a.signal(SIGSTOP);  // the owner is frozen: it takes up no command
  auto r =
      cb.request("POST", "/api/jobs/" + std::to_string(id) + "/start", "{}", "application/json");
  a.signal(SIGCONT);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 504) << r->body;
  EXPECT_NE(r->body.find("did not take the start up"), std::string::npos) << r->body;
  // Once the owner runs again it has seen the command's wake-up and looked (a health answer
  // comes after its threads ran); the expired command stays undone.
  ASSERT_TRUE(ca.request("GET", "/api/health"));
  auto store = inspect();
  for (int i = 0; i < 3; ++i) {  // three command-loop periods of the owner
    const auto job = store->get(id);
    ASSERT_TRUE(job);
    EXPECT_EQ(job->state, server::JobState::waiting);
    EXPECT_FALSE(job->start_requested);
    std::this_thread::sleep_for(500ms);
  }
  for (auto* p : {&a, &b}) {
    p->signal(SIGINT);
    EXPECT_EQ(p->wait(), 0) << p->log();
  }
}

TEST_F(ScaleOut, NodeKilledWhileStreamingLeavesItsJobInterruptedAndTheOtherGoesOn) {
  auto& a = node("a", 1, slow_machine, 1000);
  auto& b = node("b", 1, slow_machine, 1000);
  const int pa = a.start(), pb = b.start();
  ASSERT_GT(pa, 0) << a.log();
  ASSERT_GT(pb, 0) << b.log();
  HttpClient ca(ServerUrl{"127.0.0.1", pa}), cb(ServerUrl{"127.0.0.1", pb});
  const auto on_a =
      submit_job(ca, square_moves_program(2000), "text/x-gcode", R"({"machine": "a-router"})");
  const auto on_b =
      submit_job(cb, square_moves_program(2000), "text/x-gcode", R"({"machine": "b-router"})");
  for (auto [c, id] : {std::pair{&ca, on_a}, std::pair{&cb, on_b}}) {
    ASSERT_EQ(wait_state(*c, id, "waiting")["state"], "waiting");
    auto r =
        c->request("POST", "/api/jobs/" + std::to_string(id) + "/start", "{}", "application/json");
    ASSERT_TRUE(r && r->status == 200) << (r ? r->body : r.error().to_string());
    ASSERT_EQ(wait_state(*c, id, "streaming")["state"], "streaming");
  }
  a.signal(SIGKILL);
  a.wait();
  // Node b finds a's heartbeat missing (3 leases) and interrupts a's stream, never resuming it.
  auto gone = wait_state(cb, on_a, "interrupted");
  ASSERT_EQ(gone["state"], "interrupted") << b.log();
  EXPECT_EQ(gone["error"]["code"], "connection_lost");
  const auto transitions = inspect()->transitions(on_a);
  ASSERT_FALSE(transitions.empty());
  EXPECT_NE(transitions.back().reason.find("node a went silent"), std::string::npos)
      << transitions.back().reason;
  // Node b's own stream goes on.
  const auto before = get(cb, "/api/jobs/" + std::to_string(on_b));
  EXPECT_EQ(before["state"], "streaming");
  auto later = wait_job(cb, on_b, [&](const json& j) {
    return j["lines_acked"].get<std::int64_t>() > before["lines_acked"].get<std::int64_t>();
  });
  EXPECT_EQ(later["state"], "streaming");
  EXPECT_GT(later["lines_acked"].get<std::int64_t>(), before["lines_acked"].get<std::int64_t>());
  EXPECT_EQ(get(cb, "/api/jobs/" + std::to_string(on_a))["state"], "interrupted");
  b.signal(SIGINT);
  EXPECT_EQ(b.wait(), 0) << b.log();
}

}  // namespace
}  // namespace basso::e2e
