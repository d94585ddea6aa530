#pragma once
// What the job manager and its machine runners tell the outside world, as plain values: the
// HTTP layer renders them as Server-Sent Events (api_json: sse_event), tests wait on them. The
// manager never builds JSON.
//
// Contract: a sink is called on the publishing thread (a worker, a runner, an HTTP I/O thread
// carrying out an action), possibly while the manager holds its actions lock, so it must only
// queue or record the event — never call back into the JobManager.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <variant>

#include "basso/server/job.h"
#include "basso/server/machine_link.h"

namespace basso::server {

// Live, not persisted: what the streamer of a job last said (GET /api/jobs/{id}).
struct LiveStatus {
  std::optional<double> remaining_seconds;
  std::string machine_state;
};

// A committed change of a job (state or operator-visible fields); `reason` is for people.
struct JobChanged {
  Job job;
  std::string reason;
};
// The job and its files are gone (DELETE).
struct JobDeleted {
  std::int64_t id = 0;
};
// Streaming progress, throttled by the runner (about 4 a second): `job` has the counters of
// `progress` folded in; progress.remaining_seconds is the best estimate known.
struct JobProgress {
  Job job;
  LinkProgress progress;
};
// A machine's link status changed (or its live position, throttled with progress).
struct MachineChanged {
  const MachineConfig* machine = nullptr;  // the manager's config, lives as long as it
  MachineStatus status;
  std::optional<std::int64_t> current_job;
};

using JobEvent = std::variant<JobChanged, JobDeleted, JobProgress, MachineChanged>;
using JobEventSink = std::function<void(const JobEvent&)>;

}  // namespace basso::server
