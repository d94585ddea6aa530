// The fuzz harnesses (fuzz_targets.h).
#include "fuzz_targets.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/tool_library.h"
#include "basso/core/image_io.h"
#include "basso/core/mesh_io.h"
#include "basso/pipeline/job_document_json.h"
#include "basso/protocol/grbl_reply.h"
#include "basso/protocol/modbus_register_map.h"
#include "basso/server/multipart.h"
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
      {"picture", picture},
      {"mesh", mesh},
      {"grbl_reply", grbl_reply},
      {"modbus_registers", modbus_registers},
  };
  return all;
}

}  // namespace basso::fuzz
