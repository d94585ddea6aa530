#include "basso/server/config.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <boost/asio/ip/address.hpp>
#include <nlohmann/json.hpp>

#include "basso/base/file_io.h"
#include "basso/base/json_fields.h"
#include "basso/sim/grbl_faults.h"

namespace basso::server {
namespace {

using nlohmann::json;

Error config_error(const std::string& file, const std::string& field, std::string message) {
  Error e{ErrorCode::invalid_spec, std::move(message), file};
  e.field = field;
  return e;
}

using json_fields::FieldReader;

std::optional<json> parse_json(const std::string& text, const std::string& file,
                               std::vector<Error>& errors) {
  try {
    json j = json::parse(text);
    if (!j.is_object()) {
      errors.push_back(config_error(file, "", "the top level must be a JSON object"));
      return std::nullopt;
    }
    return j;
  } catch (const json::parse_error& e) {
    Error err{ErrorCode::parse_error, e.what(), file};
    errors.push_back(err);
    return std::nullopt;
  }
}

bool valid_name(const std::string& name) {  // [A-Za-z0-9_-]{1,64}
  if (name.empty() || name.size() > 64) return false;
  return std::all_of(name.begin(), name.end(),
                     [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '-'; });
}

std::optional<TransportKind> transport_from(const std::string& s) {
  if (s == "sim") return TransportKind::sim;
  if (s == "serial") return TransportKind::serial;
  if (s == "tcp") return TransportKind::tcp;
  if (s == "modbus-tcp") return TransportKind::modbus_tcp;
  if (s == "modbus-rtu") return TransportKind::modbus_rtu;
  return std::nullopt;
}

void read_transport(const json& j, const std::string& file, std::vector<Error>& errors,
                    TransportConfig& t) {
  FieldReader r(j, "transport", errors, file);
  std::string kind = "sim";
  r.read("kind", kind);
  r.read("device", t.device);
  r.read("baud", t.baud);
  r.read("host", t.host);
  r.read("port", t.port);
  r.read("sim_speedup", t.sim_speedup);
  r.read("unit_id", t.unit_id);
  r.read("faults", t.sim_faults);
  r.reject_unknown();
  auto k = transport_from(kind);
  if (!k)
    return r.problem("kind",
                     "'" + kind + "' is not one of sim, serial, tcp, modbus-tcp, modbus-rtu");
  t.kind = *k;
  const bool needs_device = t.kind == TransportKind::serial || t.kind == TransportKind::modbus_rtu;
  const bool needs_host = t.kind == TransportKind::tcp || t.kind == TransportKind::modbus_tcp;
  if (needs_device && t.device.empty()) r.problem("device", "required for transport " + kind);
  if (needs_device && t.baud <= 0) r.problem("baud", "must be > 0");
  if (needs_host && t.host.empty()) r.problem("host", "required for transport " + kind);
  if (needs_host && (t.port < 1 || t.port > 65535)) r.problem("port", "must be in 1..65535");
  if (!(t.sim_speedup > 0 && t.sim_speedup <= 1e6)) r.problem("sim_speedup", "must be in (0, 1e6]");
  const bool modbus = t.kind == TransportKind::modbus_tcp || t.kind == TransportKind::modbus_rtu;
  if (modbus && (t.unit_id < 1 || t.unit_id > 247)) r.problem("unit_id", "must be in 1..247");
  if (!t.sim_faults.empty() && t.kind != TransportKind::sim)
    r.problem("faults", "fault injection is only for transport sim");
  sim::GrblFaults faults;
  for (std::size_t i = 0; i < t.sim_faults.size(); ++i)
    if (auto ok = sim::apply_fault_spec(t.sim_faults[i], faults); !ok)
      r.problem("faults[" + std::to_string(i) + "]", ok.error().message);
}

}  // namespace

std::string_view to_string(TransportKind kind) {
  switch (kind) {
    case TransportKind::sim:
      return "sim";
    case TransportKind::serial:
      return "serial";
    case TransportKind::tcp:
      return "tcp";
    case TransportKind::modbus_tcp:
      return "modbus-tcp";
    case TransportKind::modbus_rtu:
      return "modbus-rtu";
  }
  return "sim";
}

bool DaemonConfig::is_loopback() const {
  boost::system::error_code ec;
  auto addr = boost::asio::ip::make_address(listen_host, ec);
  return !ec && addr.is_loopback();
}

std::string ConfigErrors::to_string() const {
  std::string out;
  for (const auto& e : errors) out += e.to_string() + "\n";
  return out;
}

MachineConfig parse_machine(const std::string& json_text, const std::string& source_name,
                            std::vector<Error>& errors) {
  MachineConfig m;
  m.source_file = source_name;
  auto j = parse_json(json_text, source_name, errors);
  if (!j) return m;
  FieldReader r(*j, "", errors, source_name);
  r.read("name", m.name);
  r.read("dialect", m.dialect);
  r.read("time_profile", m.time_profile);
  r.read("auto_start", m.auto_start);
  r.read("safe_z_mm", m.safe_z_mm);
  if (const json* t = r.object("transport")) read_transport(*t, source_name, errors, m.transport);
  if (const json* t = r.object("travel")) {
    FieldReader tr(*t, "travel", errors, source_name);
    tr.read("x_mm", m.travel.x_mm);
    tr.read("y_mm", m.travel.y_mm);
    tr.read("z_mm", m.travel.z_mm);
    tr.reject_unknown();
    if (!(m.travel.x_mm > 0) || !(m.travel.y_mm > 0) || !(m.travel.z_mm > 0))
      tr.problem("", "travel limits must all be > 0 mm");
  }
  r.reject_unknown();
  if (!valid_name(m.name)) r.problem("name", "must be 1-64 characters of A-Z a-z 0-9 _ -");
  if (m.dialect != "grbl" && m.dialect != "linuxcnc")
    r.problem("dialect", "'" + m.dialect + "' is not one of grbl, linuxcnc");
  if (!(m.safe_z_mm > 0 && m.safe_z_mm <= m.travel.z_mm))
    r.problem("safe_z_mm", "must be > 0 and within travel.z_mm");
  return m;
}

void validate_config(const DaemonConfig& c, std::vector<Error>& errors) {
  const std::string& f = c.source_file;
  boost::system::error_code ec;
  boost::asio::ip::make_address(c.listen_host, ec);
  if (ec)
    errors.push_back(
        config_error(f, "listen", "'" + c.listen_host + "' is not a numeric IP address"));
  else if (!c.is_loopback() && c.api_token.empty())
    errors.push_back(
        config_error(f, "api_token",
                     "listening on non-loopback address " + c.listen_host +
                         " needs an API token (set \"api_token\" or BASSO_API_TOKEN)"));
  if (!c.api_token.empty() && c.api_token.size() < 16)
    errors.push_back(config_error(f, "api_token", "must be at least 16 characters"));
  if (c.listen_port < 0 || c.listen_port > 65535)
    errors.push_back(config_error(f, "listen", "port must be in 0..65535"));
  if (c.workers < 1 || c.workers > 64)
    errors.push_back(config_error(f, "workers", "must be in 1..64"));
  if (c.io_threads < 1 || c.io_threads > 64)
    errors.push_back(config_error(f, "io_threads", "must be in 1..64"));
  if (c.limits.max_upload_bytes < 1024)
    errors.push_back(config_error(f, "limits.max_upload_bytes", "must be >= 1024"));
  if (!(c.limits.max_megapixels > 0 && c.limits.max_megapixels <= 1000))
    errors.push_back(config_error(f, "limits.max_megapixels", "must be in (0, 1000]"));
  if (c.limits.max_mesh_bytes < 1024)
    errors.push_back(config_error(f, "limits.max_mesh_bytes", "must be >= 1024"));
  if (c.limits.max_mesh_triangles < 1)
    errors.push_back(config_error(f, "limits.max_mesh_triangles", "must be >= 1"));
  if (c.limits.max_queued_jobs < 1)
    errors.push_back(config_error(f, "limits.max_queued_jobs", "must be >= 1"));
  if (c.limits.max_connections < 1 || c.limits.max_connections > 65536)
    errors.push_back(config_error(f, "limits.max_connections", "must be in 1..65536"));
  if (c.limits.max_sse_clients < 1 || c.limits.max_sse_clients > c.limits.max_connections)
    errors.push_back(
        config_error(f, "limits.max_sse_clients", "must be in 1..limits.max_connections"));
  if (!(c.limits.sse_write_timeout_s >= 0.1 && c.limits.sse_write_timeout_s <= 3600))
    errors.push_back(config_error(f, "limits.sse_write_timeout_s", "must be in 0.1..3600 seconds"));
  if (c.data_dir.empty()) errors.push_back(config_error(f, "data_dir", "must not be empty"));
  if (!valid_name(c.node_name))
    errors.push_back(config_error(f, "node_name", "must be 1..64 of [A-Za-z0-9_-]"));
  if (c.store.kind == StoreKind::postgres) {
    const auto& u = c.store.url;
    if (u.empty())
      errors.push_back(config_error(f, "store.url", "is required for kind \"postgres\""));
    else if (!u.starts_with("postgresql://") && !u.starts_with("postgres://"))
      errors.push_back(config_error(f, "store.url", "must be a postgresql:// URI"));
    if (c.store.lease_ms < 500 || c.store.lease_ms > 3'600'000)
      errors.push_back(config_error(f, "store.lease_ms", "must be in 500..3600000"));
    if (c.store.dead_after_leases < 2 || c.store.dead_after_leases > 100)
      errors.push_back(config_error(f, "store.dead_after_leases", "must be in 2..100"));
    if (c.store.command_wait_ms < 0 || c.store.command_wait_ms > 30'000)
      errors.push_back(config_error(f, "store.command_wait_ms", "must be in 0..30000"));
  } else if (!c.store.url.empty()) {
    errors.push_back(config_error(f, "store.url", "only applies to kind \"postgres\""));
  }
  if (!c.tools_file.empty() && !std::filesystem::is_regular_file(c.tools_file))
    errors.push_back(config_error(f, "tools_file", c.tools_file.string() + " does not exist"));
  for (std::size_t i = 0; i < c.machines.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (c.machines[i].name == c.machines[k].name)
        errors.push_back(config_error(c.machines[i].source_file, "name",
                                      "machine '" + c.machines[i].name +
                                          "' is defined twice (also in " +
                                          c.machines[k].source_file + ")"));
}

namespace {

void read_store(const json& j, const std::string& file, std::vector<Error>& errors,
                StoreConfig& s) {
  FieldReader r(j, "store", errors, file);
  std::string kind = "sqlite";
  r.read("kind", kind);
  r.read("url", s.url);
  r.read("lease_ms", s.lease_ms);
  r.read("dead_after_leases", s.dead_after_leases);
  r.read("command_wait_ms", s.command_wait_ms);
  r.reject_unknown();
  if (kind == "sqlite")
    s.kind = StoreKind::sqlite;
  else if (kind == "postgres")
    s.kind = StoreKind::postgres;
  else
    r.problem("kind", "'" + kind + "' is not \"sqlite\" or \"postgres\"");
}

// The host name with characters outside [A-Za-z0-9_-] replaced by '-'; "local" when empty.
std::string host_node_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0 || !*buf) return "local";
  std::string n(buf);
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-') ch = '-';
  return n.substr(0, 64);
}

// "127.0.0.1:8080", "[::1]:8080" or a bare address (port 8080).
bool split_listen(const std::string& s, std::string& host, int& port) {
  std::string port_text;
  if (!s.empty() && s.front() == '[') {
    auto close = s.find(']');
    if (close == std::string::npos) return false;
    host = s.substr(1, close - 1);
    if (close + 1 < s.size()) {
      if (s[close + 1] != ':') return false;
      port_text = s.substr(close + 2);
    }
  } else if (auto colon = s.rfind(':'); colon != std::string::npos && s.find(':') == colon) {
    host = s.substr(0, colon);
    port_text = s.substr(colon + 1);
  } else {
    host = s;
  }
  if (port_text.empty()) return !host.empty();
  if (port_text.size() > 5 || !std::all_of(port_text.begin(), port_text.end(), ::isdigit))
    return false;
  port = std::stoi(port_text);
  return !host.empty();
}

std::filesystem::path resolve(const std::filesystem::path& base, const std::filesystem::path& p) {
  if (p.empty() || p.is_absolute()) return p;
  return (base / p).lexically_normal();
}

void load_machines(DaemonConfig& c, std::vector<Error>& errors) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(c.machines_dir, ec)) {
    errors.push_back(config_error(c.source_file, "machines_dir",
                                  c.machines_dir.string() + " is not a directory"));
    return;
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(c.machines_dir, ec))
    if (entry.is_regular_file() && entry.path().extension() == ".json")
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    auto text = read_whole_file(file, "machine file");
    if (!text) {
      errors.push_back(text.error());
      continue;
    }
    std::vector<Error> local;
    MachineConfig m = parse_machine(*text, file.string(), local);
    if (m.name.empty() && local.empty()) m.name = file.stem().string();
    if (!m.time_profile.empty()) {
      m.time_profile_file = c.profiles_dir / (m.time_profile + ".json");
      if (!valid_name(m.time_profile) || !fs::is_regular_file(m.time_profile_file))
        local.push_back(
            config_error(file.string(), "time_profile",
                         "no profile '" + m.time_profile + "' in " + c.profiles_dir.string()));
    }
    errors.insert(errors.end(), local.begin(), local.end());
    c.machines.push_back(std::move(m));
  }
}

}  // namespace

std::expected<DaemonConfig, ConfigErrors> parse_config(const std::string& json_text,
                                                       const std::filesystem::path& base_dir,
                                                       const std::string& source_name) {
  std::vector<Error> errors;
  DaemonConfig c;
  c.source_file = source_name;
  auto j = parse_json(json_text, source_name, errors);
  if (!j) return std::unexpected(ConfigErrors{errors});
  FieldReader r(*j, "", errors, source_name);
  std::string listen = "127.0.0.1:8080", data_dir = "data", machines_dir = c.machines_dir.string(),
              profiles_dir = c.profiles_dir.string(), tools_file;
  r.read("listen", listen);
  r.read("data_dir", data_dir);
  r.read("workers", c.workers);
  r.read("io_threads", c.io_threads);
  r.read("machines_dir", machines_dir);
  r.read("profiles_dir", profiles_dir);
  r.read("tools_file", tools_file);
  r.read("api_token", c.api_token);
  std::optional<std::string> node_name;
  if (j->contains("node_name")) node_name.emplace();
  r.read("node_name", node_name ? *node_name : c.node_name);
  if (const json* st = r.object("store")) read_store(*st, source_name, errors, c.store);
  if (const json* l = r.object("limits")) {
    FieldReader lr(*l, "limits", errors, source_name);
    lr.read("max_upload_bytes", c.limits.max_upload_bytes);
    lr.read("max_megapixels", c.limits.max_megapixels);
    lr.read("max_queued_jobs", c.limits.max_queued_jobs);
    lr.read("max_mesh_bytes", c.limits.max_mesh_bytes);
    lr.read("max_mesh_triangles", c.limits.max_mesh_triangles);
    lr.read("max_connections", c.limits.max_connections);
    lr.read("max_sse_clients", c.limits.max_sse_clients);
    lr.read("sse_write_timeout_s", c.limits.sse_write_timeout_s);
    lr.read("max_data_bytes", c.limits.max_data_bytes);
    lr.reject_unknown();
  }
  r.reject_unknown();
  c.node_name = node_name ? *node_name : host_node_name();
  if (!split_listen(listen, c.listen_host, c.listen_port))
    r.problem("listen", "'" + listen + "' is not ADDRESS:PORT");
  if (const char* token = std::getenv("BASSO_API_TOKEN"); token && *token) c.api_token = token;
  c.data_dir = resolve(base_dir, data_dir);
  c.machines_dir = resolve(base_dir, machines_dir);
  c.profiles_dir = resolve(base_dir, profiles_dir);
  c.tools_file = resolve(base_dir, tools_file);
  load_machines(c, errors);
  validate_config(c, errors);
  if (!errors.empty()) return std::unexpected(ConfigErrors{errors});
  return c;
}

std::expected<DaemonConfig, ConfigErrors> load_config(const std::filesystem::path& path) {
  auto text = read_whole_file(path, "config file");
  if (!text) return std::unexpected(ConfigErrors{{text.error()}});
  return parse_config(*text, path.parent_path(), path.string());
}

}  // namespace basso::server
