#pragma once
// bassod's configuration: config/bassod.json plus the machine files it names.
//
// Relative paths in the file (data_dir, machines_dir, profiles_dir, tools_file) are resolved
// against the directory of the config file, so `bassod --config config/bassod.json` works from
// any working directory. Loading validates everything and lists every problem at once
// (ConfigErrors); the daemon refuses to start on any.

#include <cstdint>
#include <expected>
#include <filesystem>
#include <string>
#include <vector>

#include "basso/base/error.h"

namespace basso::server {

// How the daemon reaches a machine's controller.
enum class TransportKind { sim, serial, tcp, modbus_tcp, modbus_rtu };
std::string_view to_string(TransportKind kind);

struct TransportConfig {
  TransportKind kind = TransportKind::sim;
  std::string device;         // serial / modbus-rtu: "/dev/ttyUSB0"
  int baud = 115200;          // serial / modbus-rtu: bits per second
  std::string host;           // tcp / modbus-tcp
  int port = 0;               // tcp / modbus-tcp: 1..65535
  double sim_speedup = 20.0;  // sim: simulated seconds per wall second (> 0); 20 = 20x real time
  int unit_id = 1;            // modbus-tcp / modbus-rtu: Modbus unit (slave) id, 1..247
  // sim only: faults the simulated controller commits, as `basso sim grbl --fault` specs
  // (basso/sim/grbl_faults.h: "error@K:N", "alarm@K:N", "disconnect@K", ...). Default none.
  std::vector<std::string> sim_faults;
};

// Travel limits of the machine, mm, in work coordinates (stock top at z = 0).
struct TravelLimits {
  double x_mm = 300.0;
  double y_mm = 300.0;
  double z_mm = 60.0;
};

// One machine the daemon can stream to (config/bassod-machines/<name>.json).
struct MachineConfig {
  std::string name;  // unique; [A-Za-z0-9_-]{1,64}; the file stem by default
  TransportConfig transport;
  std::string dialect = "grbl";  // "grbl" | "linuxcnc" (the G-code writer's dialect)
  std::string time_profile;      // a time-model profile name in profiles_dir (config/machines/)
  std::filesystem::path time_profile_file;  // resolved file of that profile ("" = none)
  TravelLimits travel;
  bool auto_start = false;  // start streaming without the operator's start (stock loaded)
  double safe_z_mm = 5.0;   // clearance used by the resume-from-line preamble (> 0)
  std::string source_file;  // where this machine was read from
};

// Upload and queue limits (all > 0).
struct Limits {
  std::uint64_t max_upload_bytes = 64ull << 20;  // a request body larger than this is 413
  double max_megapixels = 40.0;                  // decoded images larger than this are refused
  int max_queued_jobs = 1000;                    // non-terminal jobs allowed at once
  std::uint64_t max_mesh_bytes = 64ull
                                 << 20;  // mesh uploads larger than this are refused (>= 1024)
  std::uint64_t max_mesh_triangles = 5'000'000;  // meshes with more triangles are refused (>= 1)
  // Open HTTP connections served at once (1..65536). Beyond it a connection may still ask
  // GET /api/health (a reserved band of 16); anything else is answered 503 and closed.
  int max_connections = 256;
  int max_sse_clients = 64;         // open GET /api/events streams (1..max_connections); more: 503
  double sse_write_timeout_s = 30;  // an event stream whose reader takes a frame longer than this
                                    // (heartbeats every 15 s included) is closed (0.1..3600)
  // Bytes the data directory (uploads, artifacts, store) may hold; a new upload or job that
  // would go over it is refused 507 (0 = no budget, the default).
  std::uint64_t max_data_bytes = 0;
};

// Where jobs, transitions, uploads and (for several nodes) the machine registry live.
enum class StoreKind { sqlite, postgres };

struct StoreConfig {
  StoreKind kind =
      StoreKind::sqlite;  // "sqlite" (default: data_dir/basso.db, one node) | "postgres"
  // postgres: a libpq URI, "postgresql://user@host:port/dbname" (postgres:// too); required.
  std::string url;
  // postgres: how long a node's claim on a generation lasts without renewal, ms (500..3600000,
  // default 30000). Renewed every third of it; a node silent that long loses the job to others.
  std::int64_t lease_ms = 30000;
  // postgres: a node whose heartbeat is older than this many leases is dead; another node moves
  // its streaming/paused jobs to interrupted (never resumed by itself). 2..100, default 3.
  int dead_after_leases = 3;
  // postgres: how long an operator action sent to a node that does not own the job's machine
  // waits for the owner's answer before 202 (pending) or 504 (not taken up), ms (0..30000,
  // default 2000).
  std::int64_t command_wait_ms = 2000;
};

struct DaemonConfig {
  std::string listen_host = "127.0.0.1";    // numeric IPv4/IPv6 address to bind
  int listen_port = 8080;                   // 0 = an ephemeral port (tests)
  std::filesystem::path data_dir = "data";  // SQLite file, uploads, artifacts
  int workers = 2;                          // generation threads (1..64)
  int io_threads = 2;                       // HTTP I/O threads (1..64)
  Limits limits;
  std::filesystem::path machines_dir = "bassod-machines";  // *.json machine definitions
  std::filesystem::path profiles_dir = "machines";         // time-model profiles (helper c's)
  std::filesystem::path tools_file;  // tool library; "" = the spec's tools only
  std::string api_token;             // Bearer token; required for a non-loopback bind
  StoreConfig store;                 // "store": the job store (docs/scale-out.md)
  // This node's name among the nodes sharing a PostgreSQL store: [A-Za-z0-9_-]{1,64}, unique
  // per node; in a config file the default is the host name (sanitised), else "local".
  std::string node_name = "local";
  std::vector<MachineConfig> machines;  // loaded from machines_dir
  std::string source_file;

  bool is_loopback() const;
};

// Every problem found, each with file and field.
struct ConfigErrors {
  std::vector<Error> errors;
  std::string to_string() const;  // one per line
};

// Parses and validates `path` and the machine files it names. The environment variable
// BASSO_API_TOKEN, when set, overrides "api_token".
std::expected<DaemonConfig, ConfigErrors> load_config(const std::filesystem::path& path);

// Validates and parses JSON text (for tests and for --listen overrides); `base_dir` resolves
// relative paths; machine files are read from the resolved machines_dir.
std::expected<DaemonConfig, ConfigErrors> parse_config(const std::string& json_text,
                                                       const std::filesystem::path& base_dir,
                                                       const std::string& source_name);

// Validates a finished config (listen/token rule, limits, machine uniqueness); appends problems.
void validate_config(const DaemonConfig& config, std::vector<Error>& errors);

// Parses one machine definition (the JSON text of a machine file).
// Appends every problem to `errors`; the result is meaningful only when none were added.
MachineConfig parse_machine(const std::string& json_text, const std::string& source_name,
                            std::vector<Error>& errors);

}  // namespace basso::server
