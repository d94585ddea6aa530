#pragma once
// Private: the jobs table's row, shared by both JobStore backends (sqlite_job_store.cpp,
// pg_job_store.cpp): its columns in order, a Job read from a row, and a Job's columns to write.
// Each backend keeps only its own SQL dialect and its driver's calls.

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "basso/server/job.h"

namespace basso::server::job_row {

// The columns in order: `id` first, then the ones a write sets (`written_columns`).
inline constexpr const char* columns =
    "id, name, machine, state, input_kind, input_file, spec_json, dry_run, start_requested, "
    "created_ms, updated_ms, started_ms, finished_ms, lines_total, lines_sent, lines_acked, "
    "last_acked_line, resume_from_line, estimated_seconds, stage_timings, warnings, error_code, "
    "error_message, error_field";
inline constexpr const char* written_columns = columns + 4;  // without "id, "
inline constexpr int column_count = 24;

// One column's value to write: SQL NULL, text, a whole number or a real.
using Value = std::variant<std::monostate, std::string, std::int64_t, double>;

// The written columns of `job` (every column but id), in `columns` order.
std::vector<Value> values(const Job& job);

// The columns of a row that need more than a cast: stage_timings and warnings (JSON arrays as
// text) and the error triple (code name, message, field; `has_error` false when code is NULL).
void read_lists(Job& job, const std::string& stage_timings, const std::string& warnings);
void read_error(Job& job, bool has_error, const std::string& code, const std::string& message,
                const std::string& field);

// A Job from one row; `Row` reads column c (0-based, in `columns` order) by int64(c), real(c),
// text(c) and null(c).
template <class Row>
Job read(const Row& row) {
  Job j;
  j.id = row.int64(0);
  j.name = row.text(1);
  j.machine = row.text(2);
  j.state = job_state_from(row.text(3)).value_or(JobState::failed);
  j.input_kind = input_kind_from(row.text(4)).value_or(InputKind::image);
  j.input_file = row.text(5);
  j.spec_json = row.text(6);
  j.dry_run = row.int64(7) != 0;
  j.start_requested = row.int64(8) != 0;
  std::int64_t* whole[] = {&j.created_ms,  &j.updated_ms,      &j.started_ms,
                           &j.finished_ms, &j.lines_total,     &j.lines_sent,
                           &j.lines_acked, &j.last_acked_line, &j.resume_from_line};
  for (int i = 0; i < 9; ++i) *whole[i] = row.int64(9 + i);
  j.estimated_seconds = row.real(18);
  read_lists(j, row.text(19), row.text(20));
  read_error(j, !row.null(21), row.text(21), row.text(22), row.text(23));
  return j;
}

}  // namespace basso::server::job_row
