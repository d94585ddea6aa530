// bassod — the basso daemon: HTTP job queue, SQLite store, workers, machines (docs/api.md).
//
//   bassod [--config FILE] [--listen ADDR:PORT] [--data-dir DIR] [--port-file FILE]
//
// Exits 2 when the configuration has problems (all of them are printed), 3 when it cannot listen
// or open its store, 0 after a graceful SIGINT/SIGTERM shutdown.
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "basso/server/daemon.h"
#include "upload_temporaries.h"

namespace {

void usage() {
  std::cout << "usage: bassod [--config FILE] [--listen ADDR:PORT] [--data-dir DIR] [--port-file "
               "FILE]\n\n"
               "Runs the basso job daemon. Defaults: --config config/bassod.json.\n"
               "--listen and --data-dir override the config file; --port-file receives the bound\n"
               "port (useful with --listen 127.0.0.1:0). SIGINT/SIGTERM stop it gracefully.\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace basso::server;
  std::string config_path = "config/bassod.json", listen, data_dir, port_file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) {
        std::cerr << "bassod: " << a << " needs a value\n";
        std::exit(2);
      }
      out = argv[++i];
    };
    if (a == "--help" || a == "-h") return usage(), 0;
    if (a == "--config")
      value(config_path);
    else if (a == "--listen")
      value(listen);
    else if (a == "--data-dir")
      value(data_dir);
    else if (a == "--port-file")
      value(port_file);
    else {
      std::cerr << "bassod: unknown option " << a << " (see --help)\n";
      return 2;
    }
  }
  auto config = load_config(config_path);
  if (config && (!listen.empty() || !data_dir.empty())) {
    // Re-validate with the overrides: a --listen on a public address still needs a token.
    if (!listen.empty()) {
      auto colon = listen.rfind(':');
      config->listen_host = listen.substr(0, colon);
      if (!config->listen_host.empty() && config->listen_host.front() == '[')
        config->listen_host = config->listen_host.substr(1, config->listen_host.size() - 2);
      config->listen_port =
          colon == std::string::npos ? 8080 : std::atoi(listen.c_str() + colon + 1);
    }
    if (!data_dir.empty()) config->data_dir = data_dir;
    std::vector<basso::Error> errors;
    validate_config(*config, errors);
    if (!errors.empty()) config = std::unexpected(ConfigErrors{errors});
  }
  if (!config) {
    std::cerr << "bassod: refusing to start, the configuration has problems:\n"
              << config.error().to_string();
    return 2;
  }
  // Block the stop signals in every thread; the main thread waits for them with sigwait.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  auto daemon = Daemon::open(*config);
  if (!daemon) {
    std::cerr << "bassod: " << daemon.error().to_string() << "\n";
    return 3;
  }
  // What a kill during an upload left (upload_temporaries.h), before anything new is written: on
  // a single-node store only this process writes the data directory, so every temporary is
  // stale; on a shared one (PostgreSQL scale-out) other nodes may be writing theirs now.
  const bool shared = config->store.kind == StoreKind::postgres;
  if (const int n = remove_stale_upload_temporaries(
          config->data_dir / "uploads",
          shared ? shared_store_temporary_age : std::chrono::minutes{0});
      n > 0)
    std::cout << "bassod: removed " << n << " upload temporar" << (n == 1 ? "y" : "ies")
              << " an earlier process left in uploads/\n";
  if (auto r = (*daemon)->start(); !r) {
    std::cerr << "bassod: " << r.error().to_string() << "\n";
    return 3;
  }
  for (const auto& rec : (*daemon)->jobs().recovered())
    std::cout << "bassod: recovered job " << rec.job_id << ": " << to_string(rec.from) << " -> "
              << to_string(rec.to) << "\n";
  const std::string host = config->listen_host.find(':') != std::string::npos
                               ? "[" + config->listen_host + "]"
                               : config->listen_host;
  std::cout << "bassod: listening on http://" << host << ":" << (*daemon)->port()
            << "/api  (data in " << config->data_dir.string() << ", " << config->machines.size()
            << " machines)" << '\n'
            << std::flush;
  if (!port_file.empty()) {
    std::ofstream tmp(port_file + ".tmp");
    tmp << (*daemon)->port() << "\n";
    tmp.close();
    std::rename((port_file + ".tmp").c_str(), port_file.c_str());
  }
  int sig = 0;
  sigwait(&stop_signals, &sig);
  std::cout << "bassod: " << (sig == SIGINT ? "SIGINT" : "SIGTERM") << ", shutting down" << '\n'
            << std::flush;
  (*daemon)->stop();
  std::cout << "bassod: stopped" << '\n' << std::flush;
  return 0;
}
