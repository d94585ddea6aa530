#include "basso/server/metrics.h"

#include <sstream>

namespace basso::server {

void Metrics::observe_generation(double seconds) {
  std::lock_guard lock(histogram_mutex_);
  for (std::size_t i = 0; i < generation_buckets_s.size(); ++i)
    if (seconds <= generation_buckets_s[i]) ++bucket_counts_[i];
  ++generation_count_;
  generation_sum_s_ += seconds;
}

std::string Metrics::render(const std::map<JobState, int>& jobs_by_state) const {
  std::ostringstream out;
  out << "# HELP basso_jobs Jobs in the store by state.\n# TYPE basso_jobs gauge\n";
  for (const auto& [state, n] : jobs_by_state)
    out << "basso_jobs{state=\"" << to_string(state) << "\"} " << n << "\n";
  out << "# HELP basso_http_requests_total HTTP responses by status class.\n"
         "# TYPE basso_http_requests_total counter\n";
  for (int i = 0; i < 5; ++i)
    out << "basso_http_requests_total{code=\"" << i + 1 << "xx\"} " << requests_by_class_[i].load()
        << "\n";
  out << "# HELP basso_stream_bytes_total Program bytes sent to machines.\n"
         "# TYPE basso_stream_bytes_total counter\n"
      << "basso_stream_bytes_total " << stream_bytes_.load() << "\n";
  out << "# HELP basso_stream_lines_total Program lines acknowledged by machines.\n"
         "# TYPE basso_stream_lines_total counter\n"
      << "basso_stream_lines_total " << stream_lines_.load() << "\n";
  out << "# HELP basso_sse_clients Connected event-stream clients.\n# TYPE basso_sse_clients "
         "gauge\n"
      << "basso_sse_clients " << sse_clients.load() << "\n";
  out << "# HELP basso_http_connections Open HTTP connections.\n# TYPE basso_http_connections "
         "gauge\n"
      << "basso_http_connections " << connections.load() << "\n";
  out << "# HELP basso_uploads_in_progress Uploads being checked.\n# TYPE "
         "basso_uploads_in_progress gauge\n"
      << "basso_uploads_in_progress " << uploads_in_progress.load() << "\n";
  out << "# HELP basso_refused_connections_total Connections refused 503 over "
         "limits.max_connections.\n"
         "# TYPE basso_refused_connections_total counter\n"
      << "basso_refused_connections_total " << refused_connections.load() << "\n";
  std::lock_guard lock(histogram_mutex_);
  out << "# HELP basso_generation_seconds Wall time from generating to ready.\n"
         "# TYPE basso_generation_seconds histogram\n";
  for (std::size_t i = 0; i < generation_buckets_s.size(); ++i)
    out << "basso_generation_seconds_bucket{le=\"" << generation_buckets_s[i] << "\"} "
        << bucket_counts_[i] << "\n";
  out << "basso_generation_seconds_bucket{le=\"+Inf\"} " << generation_count_ << "\n"
      << "basso_generation_seconds_sum " << generation_sum_s_ << "\n"
      << "basso_generation_seconds_count " << generation_count_ << "\n";
  return out.str();
}

}  // namespace basso::server
