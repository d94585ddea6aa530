// parse_job_document: the daemon's keys, the "bas_relief" section and the cam job spec, read
// from one parsed JSON value with every problem collected.
#include "basso/pipeline/job_document.h"

#include <nlohmann/json.hpp>

#include "basso/cam/job_spec_json.h"
#include "basso/pipeline/job_document_json.h"
#include "relief_spec.h"

namespace basso::pipeline {

using nlohmann::json;

std::string_view to_string(InputKind kind) {
  switch (kind) {
    case InputKind::image:
      return "image";
    case InputKind::heightmap:
      return "heightmap";
    case InputKind::gcode:
      return "gcode";
    case InputKind::mesh:
      return "mesh";
  }
  return "image";
}

std::optional<InputKind> input_kind_from(std::string_view text) {
  if (text == "image") return InputKind::image;
  if (text == "heightmap") return InputKind::heightmap;
  if (text == "gcode") return InputKind::gcode;
  if (text == "mesh") return InputKind::mesh;
  return std::nullopt;
}

namespace {

constexpr const char* kDaemonKey = " (a key of the daemon's job document, docs/api.md)";

void add(std::vector<Error>& problems, const std::string& field, std::string message) {
  Error e{ErrorCode::invalid_spec, std::move(message)};
  e.field = field;
  problems.push_back(std::move(e));
}

void read_daemon_keys(const json& doc, JobDocument& out, std::vector<Error>& problems) {
  for (std::string_view key : daemon_keys)
    if (doc.contains(key)) out.present_daemon_keys.emplace_back(key);
  auto text = [&](const char* key, std::optional<std::string>& to) {
    auto it = doc.find(key);
    if (it == doc.end()) return;
    if (!it->is_string()) return add(problems, key, std::string("must be a string") + kDaemonKey);
    to = it->get<std::string>();
  };
  text("machine", out.machine);
  text("name", out.name);
  if (auto it = doc.find("dry_run"); it != doc.end()) {
    if (!it->is_boolean())
      add(problems, "dry_run", std::string("must be true or false") + kDaemonKey);
    else
      out.dry_run = it->get<bool>();
  }
  if (auto it = doc.find("input_kind"); it != doc.end()) {
    out.input_kind = it->is_string() ? input_kind_from(it->get<std::string>()) : std::nullopt;
    if (!out.input_kind)
      add(problems, "input_kind",
          std::string("must be image, heightmap, gcode or mesh") + kDaemonKey);
  }
}

// One problem as itself, cam's own problems as cam combined them, else every problem listed.
Error report(std::vector<Error> own, std::optional<Error> cam_error,
             std::vector<Error> cam_problems, const std::string& source) {
  Error e;
  if (own.empty() && cam_error) {
    e = std::move(*cam_error);
  } else if (own.size() == 1 && cam_problems.empty()) {
    e = std::move(own.front());
  } else {
    own.insert(own.end(), cam_problems.begin(), cam_problems.end());
    e = Error{ErrorCode::invalid_spec, "job document: " + std::to_string(own.size()) + " problems"};
    for (const auto& p : own)
      e.message += "\n  " + (p.field.empty() ? std::string() : p.field + " ") + p.message;
  }
  if (e.file.empty()) e.file = source;
  return e;
}

}  // namespace

Result<JobDocument> job_document_from_json(const json& doc, const DocumentOptions& options) {
  if (!doc.is_object()) {  // cam's own words for it
    Error e{ErrorCode::invalid_spec, "job spec: 1 problem\n  the job spec must be a JSON object"};
    e.file = options.source;
    return std::unexpected(e);
  }
  JobDocument out;
  std::vector<Error> own;
  read_daemon_keys(doc, out, own);
  const InputKind kind = options.kind.value_or(out.input_kind.value_or(InputKind::image));
  std::optional<Error> cam_error;
  std::vector<Error> cam_problems;
  if (kind != InputKind::gcode) {
    if (auto relief = detail::read_relief_spec(doc, own)) out.relief = *relief;
    if (auto mesh = detail::read_mesh_relief_spec(doc, own)) {
      out.mesh_relief = mesh->options;
      out.mesh_sunken = mesh->sunken;
    }
    if (!options.tools) return fail(ErrorCode::internal, "parse_job_document needs a tool library");
    auto job = cam::parse_job_spec(doc, *options.tools, options.source, &cam_problems, daemon_keys);
    if (job)
      out.toolpath = std::move(*job);
    else
      cam_error = job.error();
  }
  if (!own.empty() || cam_error)
    return std::unexpected(
        report(std::move(own), std::move(cam_error), std::move(cam_problems), options.source));
  return out;
}

Result<JobDocument> parse_job_document(std::string_view text, const DocumentOptions& options) {
  const json doc = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded())
    return fail(ErrorCode::parse_error, "job spec is not valid JSON", options.source);
  return job_document_from_json(doc, options);
}

}  // namespace basso::pipeline
