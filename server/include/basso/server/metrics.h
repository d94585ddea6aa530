#pragma once
// Counters for GET /metrics (Prometheus text exposition format 0.0.4).

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include "basso/server/job.h"

namespace basso::server {

class Metrics {
 public:
  // Upper bounds (seconds) of the generation-time histogram buckets; +Inf is implied.
  static constexpr std::array<double, 9> generation_buckets_s = {0.1, 0.25, 0.5, 1, 2.5,
                                                                 5,   10,   30,  60};

  void count_request(int status) {
    const int cls = status / 100;
    if (cls >= 1 && cls <= 5) ++requests_by_class_[cls - 1];
  }
  void add_stream_bytes(std::uint64_t n) { stream_bytes_ += n; }
  void add_stream_lines(std::uint64_t n) { stream_lines_ += n; }
  void observe_generation(double seconds);
  std::atomic<int> sse_clients{0};          // open GET /api/events streams
  std::atomic<int> connections{0};          // open HTTP connections (event streams included)
  std::atomic<int> uploads_in_progress{0};  // uploads being parsed and checked off the I/O threads
  std::atomic<std::uint64_t> refused_connections{0};  // answered 503 for limits.max_connections
  // The exposition text; `jobs_by_state` comes from the store at scrape time.
  std::string render(const std::map<JobState, int>& jobs_by_state) const;

 private:
  std::array<std::atomic<std::uint64_t>, 5> requests_by_class_{};
  std::atomic<std::uint64_t> stream_bytes_{0}, stream_lines_{0};
  mutable std::mutex histogram_mutex_;
  std::array<std::uint64_t, generation_buckets_s.size()> bucket_counts_{};
  std::uint64_t generation_count_ = 0;
  double generation_sum_s_ = 0;
};

}  // namespace basso::server
