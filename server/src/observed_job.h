#pragma once
// A StreamJob that shows every progress snapshot it hands out to its link first, so the link's
// MachineStatus (GET /api/machines) follows the job whoever drives it. Private to server/src.

#include <functional>
#include <memory>
#include <utility>

#include "basso/protocol/stream_job.h"

namespace basso::server {

class ObservedJob final : public protocol::StreamJob {
 public:
  using Observer = std::function<void(const protocol::StreamProgress&)>;
  ObservedJob(std::unique_ptr<protocol::StreamJob> job, Observer observer)
      : job_(std::move(job)), observer_(std::move(observer)) {}

  Result<void> hold() override { return job_->hold(); }
  Result<void> resume() override { return job_->resume(); }
  Result<void> abort() override { return job_->abort(); }
  Result<void> send_command(std::string_view line) override { return job_->send_command(line); }
  Result<void> send_realtime(char byte) override { return job_->send_realtime(byte); }
  protocol::StreamProgress progress() const override { return shown(job_->progress()); }
  protocol::StreamProgress wait(std::chrono::milliseconds timeout) override {
    return shown(job_->wait(timeout));
  }
  std::vector<std::string> take_messages() override { return job_->take_messages(); }
  std::string link_description() const override { return job_->link_description(); }

 private:
  protocol::StreamProgress shown(protocol::StreamProgress p) const {
    observer_(p);
    return p;
  }

  std::unique_ptr<protocol::StreamJob> job_;
  Observer observer_;
};

}  // namespace basso::server
