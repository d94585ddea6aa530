#pragma once
// Private: the "bas_relief" and "mesh_relief" sections of a job document.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "basso/pipeline/job_document.h"

namespace basso::pipeline::detail {

// Appends a problem of `section` ("bas_relief", "mesh_relief"; field "section.field", or the
// section itself when field is ""): invalid_spec for a wrong type or name, or `code` (validate's
// invalid_argument for a value out of range).
void add_problem(std::vector<Error>& problems, std::string_view section, const std::string& field,
                 std::string message, ErrorCode code = ErrorCode::invalid_spec);

// Reads doc["bas_relief"] (absent = defaults), appending every problem (invalid_spec, field
// "bas_relief.<name>") to `problems`; nullopt when there was one.
std::optional<ReliefSpec> read_relief_spec(const nlohmann::json& doc, std::vector<Error>& problems);

struct MeshReliefSection {
  MeshReliefOptions options;             // kind bas or high (and the welding tolerance)
  std::optional<MeshSunkenSpec> sunken;  // kind sunken-lines or sunken
};

// Reads doc["mesh_relief"] (absent = defaults) onto MeshReliefOptions or, for the sunken kinds,
// MeshSunkenSpec, likewise (field "mesh_relief.<name>"; view and up as "+z", "-x", ... or "AZ,EL"
// in degrees). A key of the other family of kinds (lambda with sunken, crease_deg with bas) is a
// problem, not ignored.
std::optional<MeshReliefSection> read_mesh_relief_spec(const nlohmann::json& doc,
                                                       std::vector<Error>& problems);

}  // namespace basso::pipeline::detail
