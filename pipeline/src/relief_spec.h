#pragma once
// Private: the "bas_relief" and "mesh_relief" sections of a job document.

#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "basso/pipeline/job_document.h"

namespace basso::pipeline::detail {

// Reads doc["bas_relief"] (absent = defaults), appending every problem (invalid_spec, field
// "bas_relief.<name>") to `problems`; nullopt when there was one.
std::optional<ReliefSpec> read_relief_spec(const nlohmann::json& doc, std::vector<Error>& problems);

// Reads doc["mesh_relief"] (absent = defaults) onto MeshReliefOptions, likewise (field
// "mesh_relief.<name>"; view and up as "+z", "-x", ... or "AZ,EL" in degrees).
std::optional<MeshReliefOptions> read_mesh_relief_spec(const nlohmann::json& doc,
                                                       std::vector<Error>& problems);

}  // namespace basso::pipeline::detail
