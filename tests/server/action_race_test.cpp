// Regression for issue #10, item 1: a DELETE (or cancel) sent right after POST .../start —
// pipelined on one connection or from a second connection — must never leave the machine streaming
// a job that the API no longer knows (or streaming on while the API says cancelled). The race is
// driven many times (bounded) against a real in-process bassod and its simulated GRBL machine;
// after each round the runner and the store must agree.
#include <atomic>
#include <barrier>
#include <sstream>
#include <thread>

#include "basso/protocol/stream_program.h"
#include "server/daemon_fixture.h"

namespace basso::server {
namespace {

using nlohmann::json;
using test::DaemonFixture;

// A program that names its job in a move no other job makes (X = id + 0.125), so the simulator's
// executed lines tell which jobs the machine ran.
std::string marked_program(int marker, int moves) {
  std::string p = "G21 G90\nG0 Z5\nG0 X" + std::to_string(marker) + ".125 Y0\nG1 Z-0.5 F600\n";
  for (int i = 0; i < moves; ++i)
    p += i % 2 ? "G1 X0 Y" + std::to_string(i) + " F1200\n" : "G1 X10 F1200\n";
  return p + "G0 Z5\n";
}

std::string marker_line(int marker) { return "G0X" + std::to_string(marker) + ".125Y0"; }

// The status codes of the HTTP responses in `raw`, in order.
std::vector<int> statuses(const std::string& raw) {
  std::vector<int> out;
  for (std::size_t at = raw.find("HTTP/1.1 "); at != std::string::npos;
       at = raw.find("HTTP/1.1 ", at + 1))
    out.push_back(std::atoi(raw.c_str() + at + 9));
  return out;
}

class ActionRace : public DaemonFixture {
 protected:
  void SetUp() override { start("", {{"router1", test::sim_machine("router1", 100.0)}}); }

  std::int64_t waiting_job(int marker, int moves) {
    auto r = submit(marked_program(marker, moves), "text/x-gcode", "race.nc",
                    R"({"machine": "router1"})");
    EXPECT_EQ(r.status, 201) << r.body;
    const std::int64_t id = json_of(r)["id"];
    EXPECT_EQ(wait_state(id, "waiting")["state"], "waiting");
    return id;
  }
  std::string request(const std::string& method, std::int64_t id, const std::string& action,
                      bool close) {
    return method + " /api/jobs/" + std::to_string(id) + action +
           " HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 0\r\n" +
           (close ? "Connection: close\r\n" : "") + "\r\n";
  }
  bool executed(int marker) {
    const auto lines = daemon->jobs().link("router1")->executed_lines();
    return std::find(lines.begin(), lines.end(), marker_line(marker)) != lines.end();
  }
  // The store and the runner agree: the machine's current job, if any, is a job the store has as
  // streaming or paused.
  void expect_runner_matches_store() {
    if (auto current = daemon->jobs().machine_current_job("router1")) {
      auto job = daemon->jobs().store().get(*current);
      ASSERT_TRUE(job) << "the machine streams job " << *current
                       << ", which the store no longer has";
      EXPECT_TRUE(job->state == JobState::streaming || job->state == JobState::paused)
          << to_string(job->state);
    }
  }
  // Waits until the runner streams nothing and the job (if it still exists) is final.
  void settle(std::int64_t id) {
    if (daemon->jobs().store().get(id)) wait_state(id, "done");
    wait_machine_free("router1");
    EXPECT_FALSE(daemon->jobs().machine_current_job("router1")) << "the runner never finished";
  }
  // After a DELETE answered 204: the machine never streams that job. A later job started on the
  // same machine is taken only after the runner passed the deleted one (oldest first), so once it
  // is done the executed lines show whether the deleted job ran.
  void expect_never_streamed(int deleted_marker, int sentinel_marker) {
    const auto sentinel = waiting_job(sentinel_marker, 2);
    EXPECT_EQ(call("POST", "/api/jobs/" + std::to_string(sentinel) + "/start").status, 200);
    EXPECT_EQ(wait_state(sentinel, "done")["state"], "done");
    EXPECT_TRUE(executed(sentinel_marker));
    EXPECT_FALSE(executed(deleted_marker))
        << "the machine streamed job marker " << deleted_marker << " after the API deleted it";
  }
};

TEST_F(ActionRace, PipelinedStartThenDeleteNeverStreamsADeletedJob) {
  int deleted = 0, refused = 0, marker = 100;
  for (int round = 0; round < 12; ++round) {
    const int m = ++marker;
    const auto id = waiting_job(m, 4);
    auto raw = client->raw(request("POST", id, "/start", false) + request("DELETE", id, "", true));
    ASSERT_TRUE(raw) << raw.error().to_string();
    const auto codes = statuses(*raw);
    ASSERT_EQ(codes.size(), 2u) << *raw;
    EXPECT_EQ(codes[0], 200) << *raw;
    expect_runner_matches_store();
    if (codes[1] == 204) {
      ++deleted;
      EXPECT_FALSE(daemon->jobs().store().get(id));
      expect_never_streamed(m, ++marker);
    } else {
      ++refused;
      ASSERT_EQ(codes[1], 409) << *raw;  // the runner took it first: streaming, cannot delete
      settle(id);
      EXPECT_EQ(daemon->jobs().store().get(id)->state, JobState::done);
      EXPECT_TRUE(executed(m));
    }
    expect_runner_matches_store();
  }
  EXPECT_EQ(deleted + refused, 12);
}

TEST_F(ActionRace, StartAndDeleteFromTwoConnectionsAgree) {
  HttpClient second(ServerUrl{"127.0.0.1", daemon->port()}, config.api_token);
  int marker = 300;
  for (int round = 0; round < 12; ++round) {
    const int m = ++marker;
    const auto id = waiting_job(m, 4);
    const std::string target = "/api/jobs/" + std::to_string(id);
    std::barrier both(2);
    int start_status = 0, delete_status = 0;
    std::thread starter([&] {
      both.arrive_and_wait();
      auto r = second.request("POST", target + "/start");
      start_status = r ? r->status : -1;
    });
    both.arrive_and_wait();
    delete_status = call("DELETE", target).status;
    starter.join();
    expect_runner_matches_store();
    if (delete_status == 204) {
      EXPECT_TRUE(start_status == 200 || start_status == 404) << start_status;
      expect_never_streamed(m, ++marker);
    } else {
      ASSERT_EQ(delete_status, 409);
      EXPECT_EQ(start_status, 200);
      settle(id);
    }
    expect_runner_matches_store();
  }
}

TEST_F(ActionRace, PipelinedStartThenCancelStopsTheMachine) {
  // 300 moves at 100x take ~1.5 s: a cancel that reaches the stream stops it well before the end.
  int marker = 500;
  for (int round = 0; round < 4; ++round) {
    const int m = ++marker;
    const std::string program = marked_program(m, 300);
    const auto id = waiting_job(m, 300);
    const auto before = daemon->jobs().link("router1")->executed_lines().size();
    auto raw =
        client->raw(request("POST", id, "/start", false) + request("POST", id, "/cancel", true));
    ASSERT_TRUE(raw) << raw.error().to_string();
    const auto codes = statuses(*raw);
    ASSERT_EQ(codes.size(), 2u) << *raw;
    EXPECT_EQ(codes[1], 200) << *raw;
    settle(id);
    EXPECT_EQ(daemon->jobs().store().get(id)->state, JobState::cancelled);
    const auto ran = daemon->jobs().link("router1")->executed_lines().size() - before;
    EXPECT_LT(ran, 300u) << "the machine ran the cancelled job to its end";
    expect_runner_matches_store();
  }
}

}  // namespace
}  // namespace basso::server
