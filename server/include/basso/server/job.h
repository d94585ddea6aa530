#pragma once
// A job and its lifecycle (docs/api.md has the diagram):
//
//   queued → generating → ready ─┬─(dry_run: stops here)
//                                └→ waiting → streaming ⇄ paused → done | failed | cancelled
//   any live state → cancelled; generating/streaming/paused → failed;
//   streaming/paused → interrupted (daemon stopped or crashed; position may be lost);
//   failed | cancelled | interrupted | done → retry → queued (regenerate) or waiting (program
//   kept).
//
// `allowed_transition` is the single source of truth; the store refuses any other move.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "basso/base/error.h"
#include "basso/pipeline/job_document.h"

namespace basso::server {

enum class JobState {
  queued,
  generating,
  ready,
  waiting,
  streaming,
  paused,
  done,
  failed,
  cancelled,
  interrupted,
};
inline constexpr int job_state_count = 10;

std::string_view to_string(JobState state);
std::optional<JobState> job_state_from(std::string_view text);
bool is_terminal(JobState state);  // done, failed, cancelled, interrupted (and ready for dry runs)
bool allowed_transition(JobState from, JobState to);

// What the job was made from (the job document's input kind).
using pipeline::input_kind_from;
using pipeline::InputKind;
using pipeline::to_string;

// Operator actions and whether the state allows them; the reason names the state.
enum class JobAction { start, pause, resume, cancel, retry, remove };
std::string_view to_string(JobAction action);
// Empty when allowed, else a sentence for the 409 body.
std::string action_refusal(JobAction action, JobState state, bool dry_run);

struct StageTiming {
  std::string stage;     // "relief", "toolpath", "gcode", "dry_run"
  double seconds = 0.0;  // wall time
  friend bool operator==(const StageTiming&, const StageTiming&) = default;
};

struct Job {
  std::int64_t id = 0;
  std::string name;     // for people; defaults to the upload's file name (sanitised)
  std::string machine;  // "" for a dry run without machine
  JobState state = JobState::queued;
  InputKind input_kind = InputKind::image;
  std::string input_file;  // path under the data dir, never the client's file name
  std::string spec_json;   // the job spec as sent (minus the daemon's own keys)
  bool dry_run = false;
  bool start_requested = false;  // operator said start (or machine auto_start)
  std::int64_t created_ms = 0, updated_ms = 0, started_ms = 0,
               finished_ms = 0;  // Unix ms; 0 = not yet
  std::int64_t lines_total = 0, lines_sent = 0, lines_acked = 0;
  std::int64_t last_acked_line = 0;   // program.nc line number of the last acknowledged line
  std::int64_t resume_from_line = 1;  // program.nc line the current/next stream starts at (1-based)
  double estimated_seconds = 0.0;     // planner's run time for the whole program, 0 = unknown
  std::vector<StageTiming> stage_timings;
  std::vector<std::string> warnings;
  std::optional<Error> error;

  double progress_percent() const;
  friend bool operator==(const Job&, const Job&) = default;
};

}  // namespace basso::server
