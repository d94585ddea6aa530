// The fuzz harnesses (fuzz_targets.h).
#include "fuzz_targets.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <boost/asio/buffer.hpp>
#include <nlohmann/json.hpp>

#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/tool_library.h"
#include "basso/core/heightmap_io.h"
#include "basso/core/image_io.h"
#include "basso/core/mesh_io.h"
#include "basso/pipeline/job_document_json.h"
#include "basso/protocol/grbl_reply.h"
#include "basso/protocol/modbus_register_map.h"
#include "basso/server/event_bus.h"
#include "basso/server/job_manager.h"
#include "basso/server/job_store.h"
#include "basso/server/metrics.h"
#include "basso/server/multipart.h"
#include "basso/server/pipeline.h"
#include "http_api.h"
#include "http_request.h"
#include "json_depth.h"
#include "json_text.h"

namespace basso::fuzz {
namespace {

std::string_view text_of(Bytes b) { return {reinterpret_cast<const char*>(b.data()), b.size()}; }

// A refusal must say what is wrong; anything else is a harness failure (abort: the replay test
// and the fuzzers both see it as a crash).
template <class T>
void require_message(const Result<T>& r, const char* target) {
  if (!r && r.error().message.empty()) {
    std::fprintf(stderr, "fuzz %s: an error without a message\n", target);
    std::abort();
  }
}

void gcode(Bytes b, cam::GcodeDialect dialect, const char* name) {
  cam::ReaderOptions o;
  o.dialect = dialect;
  require_message(cam::read_gcode(text_of(b), o), name);
}
void gcode_linuxcnc(Bytes b) { gcode(b, cam::GcodeDialect::linuxcnc, "gcode_linuxcnc"); }
void gcode_grbl(Bytes b) { gcode(b, cam::GcodeDialect::grbl, "gcode_grbl"); }

// The daemon's path for a spec: depth check, strict parse, then the job document reader.
void job_document(Bytes b) {
  static const auto library = cam::load_tool_library(BASSO_SOURCE_DIR "/config/tools.json");
  if (!library) std::abort();
  const auto text = text_of(b);
  if (!server::check_json_depth(text, "spec")) return;
  auto j = server::parse_client_json(text, "spec");
  require_message(j, "job_document");
  if (!j || !j->is_object()) return;
  for (auto kind :
       {pipeline::InputKind::image, pipeline::InputKind::heightmap, pipeline::InputKind::mesh}) {
    try {
      require_message(pipeline::job_document_from_json(
                          *j, {.kind = kind, .tools = &*library, .source = "spec"}),
                      "job_document");
    } catch (const std::exception& e) {  // the daemon would answer 500: a finding
      std::fprintf(stderr, "fuzz job_document: threw %s\n", e.what());
      std::abort();
    }
  }
}

// The first line is the Content-Type's boundary parameter; the rest is the body.
void multipart(Bytes b) {
  const auto all = text_of(b);
  const auto eol = std::min(all.find('\n'), all.size());
  const auto text = all.substr(std::min(eol + 1, all.size()));
  auto boundary = server::multipart_boundary("multipart/form-data; boundary=" +
                                             std::string(all.substr(0, eol)));
  require_message(boundary, "multipart");
  auto parts = server::parse_multipart(text, boundary ? *boundary : std::string("X"));
  require_message(parts, "multipart");
  if (parts)
    for (const auto& p : *parts)
      if (p.body.data() < text.data() || p.body.data() + p.body.size() > text.data() + text.size())
        std::abort();
}

void picture(Bytes b) {
  const auto bytes = std::as_bytes(b);
  auto header = read_image_header(bytes, "upload");
  require_message(header, "picture");
  if (!header) return;
  // Decode only what the daemon would let through (limits.max_megapixels default 40; here 4).
  if (static_cast<double>(header->width) * header->height > 4e6) return;
  auto image = decode_gray_image(bytes, "upload", {.max_megapixels = 4.0});
  require_message(image, "picture");
}

void mesh(Bytes b) {
  const auto text = text_of(b);
  for (auto format : {MeshFormat::stl, MeshFormat::obj, MeshFormat::ply, MeshFormat::off})
    require_message(
        parse_mesh(text, format, "upload", {.max_bytes = 1 << 20, .max_triangles = 100000}),
        "mesh");
}

// A scratch directory of this process's own, removed when the process exits normally. In /dev/shm
// where there is one: the heightmap target writes two files per input, and a disk-backed /tmp on
// a busy machine made the replay wait on write-back (105 s wall for 9 s of CPU).
std::filesystem::path scratch_parent() {
  std::error_code ec;
  if (std::filesystem::is_directory("/dev/shm", ec)) return "/dev/shm";
  return std::filesystem::temp_directory_path();
}
struct Scratch {
  std::filesystem::path path = scratch_parent() / ("basso-fuzz-" + std::to_string(::getpid()));
  Scratch() { std::filesystem::create_directories(path); }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};
const std::filesystem::path& scratch() {
  static const Scratch s;
  return s.path;
}

// A real Api over a JobManager on SQLite in the scratch directory, never started (precheck and
// the limits need no worker); a token is set so the access check runs.
struct ApiRig {
  server::DaemonConfig config = [] {
    std::filesystem::create_directories(scratch() / "machines");
    auto c = server::parse_config(
        R"({"listen": "127.0.0.1:0", "data_dir": "api-data", "machines_dir": "machines",
            "api_token": "fuzz-token-0123456789",
            "limits": {"max_upload_bytes": 65536}})",
        scratch(), "fuzz.json");
    if (!c) {
      std::fprintf(stderr, "fuzz http_request: config: %s\n", c.error().to_string().c_str());
      std::abort();
    }
    return *c;
  }();
  std::unique_ptr<server::JobStore> store = [this] {
    std::filesystem::create_directories(config.data_dir);
    auto s = server::JobStore::open(config.data_dir / "basso.db");
    if (!s) std::abort();
    return std::move(*s);
  }();
  server::LibraryPipeline pipeline{1};
  server::Metrics metrics;
  server::EventBus bus;
  server::JobManager jobs{config, *store, pipeline, server::make_machine_link, {}, metrics};
  server::Api api{jobs, bus, metrics};
};

// An answer the daemon would write for a refused request: a 4xx status and a JSON error body
// with a message.
void require_refusal(const server::ApiResponse& r, const char* where) {
  const auto body = nlohmann::json::parse(r.body, nullptr, false);
  if (r.status < 400 || r.status > 499 || body.is_discarded() ||
      body["error"].value("message", std::string()).empty()) {
    std::fprintf(stderr, "fuzz http_request: %s answered %d %s\n", where, r.status, r.body.c_str());
    std::abort();
  }
}

// The HTTP request path up to the handler, as a session runs it (http_request.h): Beast's parser
// with the session's limits reads the header; a parse error must get its 4xx answer; the header
// becomes an ApiRequest and Api::precheck runs (token, media type, declared length); then the
// body is read under Api::body_limit, its overrun being the 413 path. The handlers themselves
// have targets of their own (job_document, multipart, picture, mesh, heightmap).
void http_request(Bytes b) {
  namespace http = boost::beast::http;
  static ApiRig rig;
  std::string_view data = text_of(b);
  server::RequestParser parser;
  server::prepare_parser(parser);
  parser.eager(false);
  boost::beast::error_code ec;
  const auto feed = [&] {  // everything the client sent, as one read would see it
    while (!ec && !data.empty() && !parser.is_done()) {
      const bool header_was_done = parser.is_header_done();
      const auto n = parser.put(boost::asio::buffer(data.data(), data.size()), ec);
      data.remove_prefix(n);
      if (ec == http::error::need_more) ec = {};
      if (n == 0 || (!header_was_done && parser.is_header_done())) break;
    }
  };
  feed();
  // The client closed: Beast's read (the session's) ends the stream when nothing came, and gives
  // the parser its end of file otherwise (put_eof asserts got_some).
  if (!ec && !parser.is_header_done()) {
    if (!parser.got_some()) return;
    parser.put_eof(ec);
  }
  if (ec) {
    if (auto r = server::malformed_request(ec)) require_refusal(*r, "a malformed header");
    return;
  }
  const server::ApiRequest request = server::request_of(parser.get());
  std::optional<std::uint64_t> length;
  if (auto l = parser.content_length()) length = *l;
  if (auto refused = rig.api.precheck(request, length))
    return require_refusal(*refused, "precheck");
  parser.body_limit(rig.api.body_limit(request.method, request.target));
  parser.eager(true);
  feed();
  if (!ec && !parser.is_done()) parser.put_eof(ec);
  if (ec == http::error::body_limit) return;  // the session's 413 (tests/server)
  if (ec) {
    if (auto r = server::malformed_request(ec)) require_refusal(*r, "a malformed body");
    return;
  }
  (void)server::heavy_request(request);
}

// A heightmap upload as the loader sees it: two files. The input's first line is the sidecar
// (`<name>.json`), the rest the PNG, written to a directory of this process's own; what loads must
// be the size the sidecar says, with finite heights and a mask of the right size.
void heightmap(Bytes b) {
  const auto& dir = scratch();
  const auto all = text_of(b);
  const auto eol = std::min(all.find('\n'), all.size());
  const std::string png = (dir / "h.png").string();
  std::ofstream(heightmap_sidecar_path(png), std::ios::binary | std::ios::trunc)
      << all.substr(0, eol);
  std::ofstream(png, std::ios::binary | std::ios::trunc)
      << all.substr(std::min(eol + 1, all.size()));
  auto field = load_heightmap(png, {.max_megapixels = 4.0});
  require_message(field, "heightmap");
  if (!field) return;
  const auto n = static_cast<std::size_t>(field->rows) * static_cast<std::size_t>(field->cols);
  bool whole = field->rows > 0 && field->cols > 0 && field->heights.size() == n &&
               (field->mask.empty() || field->mask.size() == n);
  for (float z : field->heights) whole = whole && std::isfinite(z);
  if (!whole) {
    std::fprintf(stderr, "fuzz heightmap: a loaded field of the wrong size or with a NaN\n");
    std::abort();
  }
}

void grbl_reply(Bytes b) {
  const auto text = text_of(b);
  std::size_t start = 0;
  while (start <= text.size()) {  // one reply per line, as the streamer reads them
    auto end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    (void)protocol::grbl::parse_reply(text.substr(start, end - start));
    (void)protocol::grbl::parse_opt_message(text.substr(start, end - start));
    start = end + 1;
  }
}

// The bytes as big-endian registers, raw and laid over a valid status block (so the checks past
// the magic and version are reached too); the first register is also a payload length.
void modbus_registers(Bytes b) {
  namespace mb = protocol::modbus;
  std::vector<std::uint16_t> words(b.size() / 2);
  for (std::size_t i = 0; i < words.size(); ++i)
    words[i] = static_cast<std::uint16_t>(b[2 * i] << 8 | b[2 * i + 1]);
  require_message(mb::decode_status(words), "modbus_registers");
  auto block = mb::encode_status(mb::ModbusStatus{});
  for (std::size_t i = 0; i < words.size(); ++i) block[(i * 7) % block.size()] ^= words[i];
  require_message(mb::decode_status(block), "modbus_registers");
  if (!words.empty()) (void)mb::decode_payload(std::span(words).subspan(1), words[0]);
}

}  // namespace

const std::vector<Target>& targets() {
  static const std::vector<Target> all = {
      {"gcode_linuxcnc", gcode_linuxcnc},
      {"gcode_grbl", gcode_grbl},
      {"job_document", job_document},
      {"multipart", multipart},
      {"http_request", http_request},
      {"picture", picture},
      {"mesh", mesh},
      {"heightmap", heightmap},
      {"grbl_reply", grbl_reply},
      {"modbus_registers", modbus_registers},
  };
  return all;
}

}  // namespace basso::fuzz
