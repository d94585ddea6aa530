#include "basso/server/daemon.h"

#include <algorithm>
#include <filesystem>
#include <thread>

#include "api_json.h"
#include "pg_event_log.h"

namespace basso::server {

Result<std::unique_ptr<Daemon>> Daemon::open(const DaemonConfig& config, LinkFactory links) {
  std::unique_ptr<Daemon> d(new Daemon());
  d->config_ = config;
  // Each generation worker's share of the cores (base/parallel.h).
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  d->pipeline_ = LibraryPipeline(std::max(1, cores / std::max(1, config.workers)));
  std::error_code ec;
  for (const char* sub : {"", "uploads", "jobs"}) {
    std::filesystem::create_directories(config.data_dir / sub, ec);
    if (ec)
      return fail(ErrorCode::io_error, "cannot create the data directory: " + ec.message(),
                  (config.data_dir / sub).string());
  }
  auto store = config.store.kind == StoreKind::postgres
                   ? open_postgres(config.store.url, config.node_name)
                   : JobStore::open(config.data_dir / "basso.db");
  if (!store) return std::unexpected(store.error());
  d->store_ = std::move(*store);
  // The manager speaks typed events; the HTTP side hears them as SSE JSON on the bus: at once
  // on one node; on several through the shared numbered events table (pg_event_log.h), where
  // the store writes job events in the transaction of their change and the rest is appended.
  if (config.store.kind == StoreKind::postgres) {
    auto log = PgEventLog::open(config.store.url, config.node_name, d->events_);
    if (!log) return std::unexpected(log.error());
    d->event_log_ = std::move(*log);
  }
  auto to_bus = [bus = &d->events_, log = d->event_log_.get()](const JobEvent& e) {
    if (log && (std::holds_alternative<JobChanged>(e) || std::holds_alternative<JobDeleted>(e)))
      return;  // in the table already
    auto [type, data] = sse_event(e);
    if (log)
      (void)log->append(type, data);  // a database away loses the progress event, not a state
    else
      bus->publish(std::move(type), std::move(data));
  };
  d->jobs_ = std::make_unique<JobManager>(d->config_, *d->store_, d->pipeline_, std::move(links),
                                          to_bus, d->metrics_);
  d->http_ = std::make_unique<HttpServer>(*d->jobs_, d->events_, d->metrics_);
  return d;
}

Daemon::~Daemon() { stop(); }

Result<void> Daemon::start() {
  if (event_log_) event_log_->start([jobs = jobs_.get()] { jobs->wake_commands(); });
  if (auto r = jobs_->start(); !r) return r;
  return http_->start();
}

void Daemon::stop() {
  if (stopped_) return;
  stopped_ = true;
  http_->stop();
  jobs_->shutdown();
  if (event_log_) event_log_->stop();
}

}  // namespace basso::server
