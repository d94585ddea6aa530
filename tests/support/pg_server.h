#pragma once
// A real PostgreSQL 15 server for the tests that need one (Debian's postgresql-15,
// scripts/deps.sh): initdb in a fresh temporary directory, loopback only, a free port, fsync=off,
// stopped and removed when the object goes. PostgreSQL refuses to run as root, so under root the
// server runs as the `postgres` user (runuser) in a directory it owns. Never skips: start() says
// why it failed.

#include <netinet/in.h>
#include <pwd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace basso::test {

class PgServer {
 public:
  PgServer() = default;
  ~PgServer() {
    if (started_) (void)run(bin("pg_ctl") + " -D " + data() + " -m immediate -w stop");
    std::error_code ec;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ec);
  }
  PgServer(const PgServer&) = delete;
  PgServer& operator=(const PgServer&) = delete;

  // "" when the server runs; else what went wrong (with the server's log).
  std::string start() {
    dir_ = std::filesystem::temp_directory_path() / ("basso-pg-" + std::to_string(::getpid()) +
                                                     "-" + std::to_string(std::random_device{}()));
    std::filesystem::create_directories(dir_);
    if (::geteuid() == 0) {
      const passwd* pw = ::getpwnam("postgres");
      if (!pw) return "no `postgres` user (install postgresql-15: scripts/deps.sh)";
      if (::chown(dir_.c_str(), pw->pw_uid, pw->pw_gid) != 0)
        return "cannot chown " + dir_.string();
    }
    if (!std::filesystem::exists(bin("initdb")))
      return bin("initdb") + " is missing (install postgresql-15: scripts/deps.sh)";
    if (int rc =
            run(bin("initdb") + " -D " + data() + " -A trust -U postgres --no-sync -E UTF8 > " +
                (dir_ / "initdb.log").string() + " 2>&1");
        rc != 0)
      return "initdb failed (" + std::to_string(rc) + "): " + slurp(dir_ / "initdb.log");
    port_ = free_port();
    const std::string opts =
        "-c fsync=off -c synchronous_commit=off -c full_page_writes=off "
        "-c listen_addresses=127.0.0.1 -c max_connections=200 -p " +
        std::to_string(port_) + " -k " + dir_.string();
    if (int rc = run(bin("pg_ctl") + " -D " + data() + " -l " + (dir_ / "server.log").string() +
                     " -o '" + opts + "' -w -t 60 start > /dev/null 2>&1");
        rc != 0)
      return "pg_ctl start failed (" + std::to_string(rc) + "): " + slurp(dir_ / "server.log");
    started_ = true;
    return {};
  }

  // A fresh, empty database; its libpq URI.
  std::string create_database() {
    static std::atomic<int> n{0};
    const std::string name = "basso_" + std::to_string(n++);
    if (run(bin("psql") + " -q -h 127.0.0.1 -p " + std::to_string(port_) +
            " -U postgres -d postgres -c 'CREATE DATABASE " + name + "' > /dev/null 2>&1") != 0)
      return {};
    return url(name);
  }
  std::string url(const std::string& db) const {
    return "postgresql://postgres@127.0.0.1:" + std::to_string(port_) + "/" + db;
  }
  int port() const { return port_; }

 private:
  static std::string bin(const std::string& tool) { return "/usr/lib/postgresql/15/bin/" + tool; }
  std::string data() const { return (dir_ / "data").string(); }
  // Under root, as the postgres user (from a directory it may enter).
  static int run(const std::string& command) {
    const std::string full =
        ::geteuid() == 0 ? "cd / && runuser -u postgres -- sh -c \"" + command + "\"" : command;
    return std::system(full.c_str());
  }
  static std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static int
  free_port() {  // the kernel's pick; a race with another binder is unlikely and fails loudly
    int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    int port = 0;
    if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
      port = ntohs(a.sin_port);
    ::close(fd);
    return port;
  }

  std::filesystem::path dir_;
  int port_ = 0;
  bool started_ = false;
};

// One server per test binary, started on first use and stopped at exit; `error` says why not.
inline PgServer& shared_pg_server(std::string& error) {
  static PgServer server;
  static const std::string why = server.start();
  error = why;
  return server;
}

}  // namespace basso::test
