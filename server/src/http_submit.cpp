// Api handlers that create jobs: POST /api/jobs (multipart or JSON) and POST /api/uploads.
#include <algorithm>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "api_json.h"
#include "basso/base/file_io.h"
#include "basso/base/text_position.h"
#include "basso/core/image_io.h"
#include "basso/core/mesh_clean.h"
#include "basso/core/mesh_io.h"
#include "basso/pipeline/job_document_json.h"
#include "basso/server/multipart.h"
#include "http_api.h"
#include "json_depth.h"
#include "json_text.h"
#include "pipeline_stages.h"

namespace basso::server {

using nlohmann::json;

namespace {

struct Detected {
  InputKind kind = InputKind::image;
  std::string extension;
};

Error field_error(ErrorCode code, const std::string& field, std::string message) {
  Error e{code, std::move(message)};
  e.field = field;
  return e;
}

std::string sniff_image(std::string_view b) {
  if (b.size() >= 8 && b.substr(0, 8) == "\x89PNG\r\n\x1a\n") return ".png";
  if (b.size() >= 3 && b.substr(0, 3) == "\xff\xd8\xff") return ".jpg";
  if (b.size() >= 4 && (b.substr(0, 4) == std::string_view("II*\0", 4) ||
                        b.substr(0, 4) == std::string_view("MM\0*", 4)))
    return ".tif";
  if (b.size() >= 2 && b.substr(0, 2) == "BM") return ".bmp";
  return {};
}

bool gcode_name(const std::string& name) {
  auto dot = name.find_last_of('.');
  if (dot == std::string::npos) return false;
  std::string ext = name.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* e : {"nc", "gcode", "ngc", "tap", "gc", "cnc"})
    if (ext == e) return true;
  return false;
}

bool upload_id_syntax(const std::string& id) {  // [0-9a-f]{32}
  return id.size() == 32 && std::all_of(id.begin(), id.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

// The input's kind from its declared type and its first bytes; the client's file name is only a
// hint for application/octet-stream and is never used as a path.
Result<Detected> detect_input(const std::string& content_type, std::string_view bytes,
                              const std::string& client_name, std::optional<InputKind> requested) {
  const std::string type = media_type(content_type);
  const bool generic = type.empty() || type == "application/octet-stream";
  const std::string image_ext = sniff_image(bytes);
  const bool image_type =
      type == "image/png" || type == "image/jpeg" || type == "image/tiff" || type == "image/bmp";
  const bool gcode_type = type == "text/x-gcode" || type == "text/plain" ||
                          type == "application/x-gcode" || type == "text/x.gcode";
  // 3D models: by declared type, else by the client's extension or the content (sniff_mesh_format).
  const bool mesh_type = type == "model/stl" || type == "model/x.stl-binary" ||
                         type == "model/x.stl-ascii" || type == "application/sla" ||
                         type == "model/obj" || type == "application/ply" ||
                         type == "model/x-ply" || type == "model/off";
  const auto named_mesh = mesh_format_from_name(client_name);
  const bool named_gcode = gcode_name(client_name);
  if (mesh_type || ((generic || type == "text/plain") && named_mesh) ||
      (generic && image_ext.empty() && !named_gcode && sniff_mesh_format(bytes)) ||
      requested == InputKind::mesh) {
    auto format = type == "model/obj" ? std::optional(MeshFormat::obj)
                  : type == "application/ply" || type == "model/x-ply"
                      ? std::optional(MeshFormat::ply)
                  : type == "model/off" ? std::optional(MeshFormat::off)
                  : mesh_type           ? std::optional(MeshFormat::stl)
                                        : named_mesh;
    if (!format) format = sniff_mesh_format(bytes);
    if (!format)
      return fail(ErrorCode::bad_format,
                  "the file is not a mesh basso reads (STL, OBJ, PLY or OFF)");
    if (requested && requested != InputKind::mesh)
      return std::unexpected(field_error(ErrorCode::invalid_spec, "input_kind",
                                         "a 3D model can only be a mesh input"));
    return Detected{InputKind::mesh, "." + [&] {
                      std::string ext(to_string(*format));
                      for (char& c : ext)
                        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
                      return ext;
                    }()};
  }
  if (image_type || (generic && !image_ext.empty())) {
    if (image_ext.empty())
      return fail(ErrorCode::bad_format, "the file is declared " + type + " but is not an image");
    if (requested == InputKind::gcode)
      return std::unexpected(
          field_error(ErrorCode::invalid_spec, "input_kind", "an image cannot be a G-code input"));
    return Detected{requested.value_or(InputKind::image), image_ext};
  }
  if (gcode_type || (generic && gcode_name(client_name))) {
    if (bytes.find('\0') != std::string_view::npos)
      return fail(ErrorCode::bad_format, "G-code must be text");
    if (requested && requested != InputKind::gcode)
      return std::unexpected(field_error(ErrorCode::invalid_spec, "input_kind",
                                         "a text file can only be a G-code input"));
    return Detected{InputKind::gcode, ".nc"};
  }
  return fail(ErrorCode::unsupported_media_type,
              "unsupported input type '" + (type.empty() ? std::string("(none)") : type) +
                  "': send image/png, image/jpeg, image/tiff, image/bmp, text/x-gcode, model/stl, "
                  "model/obj or application/ply");
}

std::string random_id() {
  std::random_device rd;
  std::uniform_int_distribution<int> d(0, 15);
  std::string s;
  for (int i = 0; i < 32; ++i) s += "0123456789abcdef"[d(rd)];
  return s;
}

// A display name from the client's file name: safe characters only, at most 64.
std::string display_name(const std::string& client_name) {
  std::string base = client_name.substr(client_name.find_last_of("/\\") == std::string::npos
                                            ? 0
                                            : client_name.find_last_of("/\\") + 1);
  std::string out;
  for (char c : base)
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' || c == ' ')
      out += c;
  while (!out.empty() && out.front() == '.') out.erase(out.begin());
  return out.substr(0, 64);
}

// The daemon's own keys of a job request, taken out of `spec` (top-level) or given as overrides.
struct JobKeys {
  std::string machine, name;
  bool dry_run = false;
  std::optional<InputKind> input_kind;
};

Result<JobKeys> take_job_keys(json& spec) {
  JobKeys k;
  auto str = [&](const char* key, std::string& out) -> Result<void> {
    if (!spec.contains(key)) return {};
    if (!spec[key].is_string())
      return std::unexpected(field_error(ErrorCode::invalid_spec, key, "must be a string"));
    out = spec[key].get<std::string>();
    spec.erase(key);
    return {};
  };
  if (auto r = str("machine", k.machine); !r) return std::unexpected(r.error());
  if (auto r = str("name", k.name); !r) return std::unexpected(r.error());
  std::string kind;
  if (auto r = str("input_kind", kind); !r) return std::unexpected(r.error());
  if (!kind.empty()) {
    k.input_kind = input_kind_from(kind);
    if (!k.input_kind)
      return std::unexpected(field_error(ErrorCode::invalid_spec, "input_kind",
                                         "must be image, heightmap, gcode or mesh"));
  }
  if (spec.contains("dry_run")) {
    if (!spec["dry_run"].is_boolean())
      return std::unexpected(
          field_error(ErrorCode::invalid_spec, "dry_run", "must be true or false"));
    k.dry_run = spec["dry_run"].get<bool>();
    spec.erase("dry_run");
  }
  return k;
}

// The spec read as the job document it will be generated from, without writing it out again:
// the relief section and the cam job spec, every problem at once (daemon keys already taken).
Result<void> check_job_document(const json& spec, InputKind kind,
                                const std::filesystem::path& tools_file) {
  if (kind == InputKind::gcode) return {};
  auto library = daemon_tool_library(tools_file);
  if (!library) return std::unexpected(library.error());
  auto doc =
      pipeline::job_document_from_json(spec, {.kind = kind, .tools = &*library, .source = "spec"});
  if (!doc) return std::unexpected(doc.error());
  return {};
}

Result<json> parse_spec_text(std::string_view text, const std::string& where) {
  if (text.empty()) return json::object();
  if (auto deep = check_json_depth(text, where); !deep) return std::unexpected(deep.error());
  auto j = parse_client_json(text, where);  // 400 malformed, 422 number out of range (json_text.h)
  if (j && !j->is_object())
    return std::unexpected(field_error(ErrorCode::invalid_spec, where, "must be a JSON object"));
  return j;
}

}  // namespace

namespace {

// Checks an input's bytes against the limits (image header only, nothing decoded).
Result<void> check_input(const Detected& d, std::string_view bytes, const Limits& limits) {
  if (bytes.empty()) return fail(ErrorCode::bad_format, "the input file is empty");
  if (d.kind == InputKind::gcode) return {};
  if (d.kind ==
      InputKind::mesh) {  // parsed and welded here, so a bad model is a 4xx, not a failed job
    if (bytes.size() > limits.max_mesh_bytes)
      return fail(ErrorCode::too_large,
                  "the mesh has " + std::to_string(bytes.size()) + " bytes, over the limit of " +
                      std::to_string(limits.max_mesh_bytes) + " (limits.max_mesh_bytes)");
    const auto format = mesh_format_from_name(d.extension);
    auto mesh = parse_mesh(
        bytes, format.value_or(MeshFormat::stl), "upload" + d.extension,
        {.max_bytes = limits.max_mesh_bytes, .max_triangles = limits.max_mesh_triangles});
    if (!mesh) {
      Error e = mesh.error();
      if (e.code == ErrorCode::too_large) e.message += " (limits.max_mesh_triangles)";
      return std::unexpected(e);
    }
    if (auto clean = clean_mesh(*mesh, "upload" + d.extension); !clean)
      return std::unexpected(clean.error());
    return {};
  }
  auto header = read_image_header(std::as_bytes(std::span(bytes.data(), bytes.size())), "upload");
  if (!header) return std::unexpected(header.error());
  const double mp = static_cast<double>(header->width) * header->height / 1e6;
  if (mp > limits.max_megapixels)
    return fail(ErrorCode::too_large,
                "the image has " + std::to_string(mp) + " megapixels, over the limit of " +
                    std::to_string(limits.max_megapixels) + " (limits.max_megapixels)");
  return {};
}

// Bytes the data directory holds now (files only; what vanishes meanwhile counts as 0).
std::uint64_t data_dir_bytes(const std::filesystem::path& data_dir) {
  std::uint64_t total = 0;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(data_dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    std::error_code size_ec;
    if (it->is_regular_file(size_ec)) {
      const auto n = it->file_size(size_ec);
      if (!size_ec) total += n;
    }
  }
  return total;
}

// limits.max_data_bytes: refuses `incoming` more bytes (a new upload, or a new job's artifacts
// when 0) once the data directory would be over the budget. 507 Insufficient Storage.
std::optional<Error> over_data_budget(const DaemonConfig& c, std::uint64_t incoming) {
  const std::uint64_t budget = c.limits.max_data_bytes;
  if (budget == 0) return std::nullopt;
  const std::uint64_t used = data_dir_bytes(c.data_dir);
  if (used + incoming < budget || (incoming == 0 && used < budget)) return std::nullopt;
  return Error{ErrorCode::too_large,
               "the data directory holds " + std::to_string(used) + " bytes" +
                   (incoming ? " and this upload has " + std::to_string(incoming) : std::string()) +
                   ": over the budget of " + std::to_string(budget) +
                   " bytes (limits.max_data_bytes); delete finished jobs to make room"};
}

// store_bytes's refusal for a full file system is a 507 like the budget's; others as their code.
int stored_status(const Error& e) { return e.code == ErrorCode::too_large ? 507 : 0; }

// The stored upload of a request that was refused after all: removed, so a refusal leaves nothing.
void discard_stored(const std::filesystem::path& data_dir, const std::string& relative) {
  std::error_code ec;
  std::filesystem::remove(data_dir / relative, ec);
}

Result<std::string> store_bytes(const std::filesystem::path& data_dir, const std::string& id,
                                const std::string& ext, std::string_view bytes) {
  std::error_code ec;
  std::filesystem::create_directories(data_dir / "uploads", ec);
  std::string relative = "uploads/" + id + ext;
  if (auto ok = write_durably(data_dir / relative, bytes); !ok) {  // complete or absent, on disk
    // A full file system is the client's to know about (507, like the budget), not a 502.
    const auto space = std::filesystem::space(data_dir, ec);
    if (!ec && space.available < bytes.size() + 65536)
      return fail(ErrorCode::too_large,
                  "the data directory's file system is full (" + std::to_string(space.available) +
                      " bytes free, the upload has " + std::to_string(bytes.size()) +
                      "): delete finished jobs to make room",
                  data_dir.string());
    return fail(ErrorCode::io_error, "cannot store the upload: " + ok.error().message);
  }
  return relative;
}

}  // namespace

ApiResponse Api::submit_job(const ApiRequest& req) {
  const std::string type = media_type(req.content_type);
  if (type == "multipart/form-data") return submit_multipart(req);
  if (type == "application/json") return submit_json(req);
  return error(Error{ErrorCode::unsupported_media_type,
                     "POST /api/jobs takes multipart/form-data or application/json"});
}

ApiResponse Api::submit_multipart(const ApiRequest& req) {
  auto boundary = multipart_boundary(req.content_type);
  if (!boundary) return error(boundary.error());
  auto parts = parse_multipart(req.body, *boundary);
  if (!parts) return error(parts.error());
  const FormPart* file = nullptr;
  std::string_view spec_text;
  std::map<std::string, std::string> fields;
  for (const auto& p : *parts) {
    if (p.name == "file" || (p.has_filename && p.name != "spec"))
      file = &p;
    else if (p.name == "spec")
      spec_text = p.body;
    else
      fields[p.name] = std::string(p.body);
  }
  if (!file)
    return error(field_error(ErrorCode::invalid_spec, "file",
                             "the multipart body has no 'file' part with the input"));
  auto spec = parse_spec_text(spec_text, "spec");
  if (!spec) return error(spec.error());
  for (const auto& [key, value] : fields)  // text fields go into JSON: UTF-8 only (issue 18 item 7)
    if (!is_utf8(value))
      return error(field_error(ErrorCode::invalid_spec, key, "is not valid UTF-8 text"));
  for (const char* key : {"machine", "name", "input_kind"})
    if (fields.count(key)) (*spec)[key] = fields[key];
  if (fields.count("dry_run"))
    (*spec)["dry_run"] = fields["dry_run"] == "true" || fields["dry_run"] == "1";
  auto keys = take_job_keys(*spec);
  if (!keys) return error(keys.error());
  auto detected = detect_input(file->content_type, file->body, file->filename, keys->input_kind);
  if (!detected) return error(detected.error());
  if (auto ok = check_job_document(*spec, detected->kind, jobs_.config().tools_file); !ok)
    return error(ok.error());
  if (auto ok = check_input(*detected, file->body, jobs_.config().limits); !ok)
    return error(ok.error());
  if (auto over = over_data_budget(jobs_.config(), file->body.size())) return error(*over, 507);
  auto stored = store_bytes(jobs_.config().data_dir, random_id(), detected->extension, file->body);
  if (!stored) return error(stored.error(), stored_status(stored.error()));
  SubmitRequest s{
      detected->kind, *stored,
      spec->dump(),   keys->name.empty() ? display_name(utf8_lossy(file->filename)) : keys->name,
      keys->machine,  keys->dry_run};
  auto job = jobs_.submit(s);
  if (!job) {  // unknown machine (422), queue full (429), shutting down (409): nothing kept
    discard_stored(jobs_.config().data_dir, *stored);
    return error(job.error(), job.error().code == ErrorCode::too_large ? 429 : 0);
  }
  ApiResponse r;
  r.status = 201;
  r.body = job_json(*job).dump();
  r.headers.emplace_back("Location", "/api/jobs/" + std::to_string(job->id));
  return r;
}

ApiResponse Api::submit_json(const ApiRequest& req) {
  auto body = parse_spec_text(req.body, "body");
  if (!body) return error(body.error());
  if (!body->contains("upload_id") || !(*body)["upload_id"].is_string())
    return error(field_error(ErrorCode::invalid_spec, "upload_id",
                             "required: the id POST /api/uploads returned"));
  const std::string id = (*body)["upload_id"].get<std::string>();
  auto upload = upload_id_syntax(id) ? jobs_.store().find_upload(id) : std::nullopt;
  if (!upload)
    return error(field_error(ErrorCode::invalid_spec, "upload_id", "no upload '" + id + "'"));
  json spec = json::object();
  if (body->contains("spec")) {
    if (!(*body)["spec"].is_object())
      return error(field_error(ErrorCode::invalid_spec, "spec", "must be an object"));
    spec = (*body)["spec"];
  }
  for (const char* key : {"machine", "name", "input_kind", "dry_run"})
    if (body->contains(key)) spec[key] = (*body)[key];
  auto keys = take_job_keys(spec);
  if (!keys) return error(keys.error());
  InputKind kind = upload->kind;
  if (const std::optional<InputKind> wanted = keys->input_kind) {
    auto family = [](InputKind k) { return k == InputKind::heightmap ? InputKind::image : k; };
    if (family(kind) != family(*wanted))
      return error(
          field_error(ErrorCode::invalid_spec, "input_kind", "does not match the uploaded file"));
    kind = *wanted;
  }
  if (auto ok = check_job_document(spec, kind, jobs_.config().tools_file); !ok)
    return error(ok.error());
  if (auto over = over_data_budget(jobs_.config(), 0)) return error(*over, 507);
  SubmitRequest s{kind,          upload->path,
                  spec.dump(),   keys->name.empty() ? "upload " + id.substr(0, 8) : keys->name,
                  keys->machine, keys->dry_run};
  auto job = jobs_.submit(s);
  if (!job) return error(job.error(), job.error().code == ErrorCode::too_large ? 429 : 0);
  ApiResponse r;
  r.status = 201;
  r.body = job_json(*job).dump();
  r.headers.emplace_back("Location", "/api/jobs/" + std::to_string(job->id));
  return r;
}

ApiResponse Api::upload(const ApiRequest& req) {
  const auto q = req.target.find("kind=heightmap");
  std::optional<InputKind> requested;
  if (q != std::string::npos) requested = InputKind::heightmap;
  auto detected = detect_input(req.content_type, req.body, "", requested);
  if (!detected) return error(detected.error());
  if (auto ok = check_input(*detected, req.body, jobs_.config().limits); !ok)
    return error(ok.error());
  if (auto over = over_data_budget(jobs_.config(), req.body.size())) return error(*over, 507);
  const std::string id = random_id();
  auto stored = store_bytes(jobs_.config().data_dir, id, detected->extension, req.body);
  if (!stored) return error(stored.error(), stored_status(stored.error()));
  Upload u{id, *stored, detected->kind, detected->extension,
           static_cast<std::int64_t>(req.body.size())};
  if (auto r = jobs_.store().add_upload(u); !r) {
    discard_stored(jobs_.config().data_dir, *stored);
    return error(r.error());
  }
  ApiResponse r;
  r.status = 201;
  r.body =
      json{{"upload_id", id}, {"input_kind", std::string(to_string(u.kind))}, {"bytes", u.bytes}}
          .dump();
  return r;
}

}  // namespace basso::server
