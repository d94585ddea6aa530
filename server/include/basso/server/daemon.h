#pragma once
// bassod assembled: store + pipeline + job manager + HTTP server over one DaemonConfig. Used by
// main_bassod.cpp and by the in-process server tests.

#include <memory>

#include "basso/server/config.h"
#include "basso/server/event_bus.h"
#include "basso/server/http_server.h"
#include "basso/server/job_manager.h"
#include "basso/server/job_store.h"
#include "basso/server/metrics.h"
#include "basso/server/pipeline.h"

namespace basso::server {

class PgEventLog;

class Daemon {
 public:
  // Creates the data directory and opens the store (data_dir/basso.db, or PostgreSQL when
  // config.store says so).
  static Result<std::unique_ptr<Daemon>> open(const DaemonConfig& config,
                                              LinkFactory links = make_machine_link);
  ~Daemon();

  // Recovery, workers and runners, then the listener.
  Result<void> start();
  // Graceful: stop accepting, feed-hold streaming machines and mark their jobs interrupted,
  // persist, join. Idempotent.
  void stop();

  int port() const { return http_->port(); }
  JobManager& jobs() { return *jobs_; }
  JobStore& store() { return *store_; }
  EventBus& events() { return events_; }
  Metrics& metrics() { return metrics_; }

 private:
  Daemon() = default;
  DaemonConfig config_;
  EventBus events_;
  Metrics metrics_;
  LibraryPipeline pipeline_;
  std::unique_ptr<JobStore> store_;
  std::unique_ptr<PgEventLog> event_log_;  // several nodes: the shared, numbered events
  std::unique_ptr<JobManager> jobs_;
  std::unique_ptr<HttpServer> http_;
  bool stopped_ = false;
};

}  // namespace basso::server
