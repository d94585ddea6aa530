#pragma once
// Private: the "bas_relief" section of a job document.

#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "basso/pipeline/job_document.h"

namespace basso::pipeline::detail {

// Reads doc["bas_relief"] (absent = defaults), appending every problem (invalid_spec, field
// "bas_relief.<name>") to `problems`; nullopt when there was one.
std::optional<ReliefSpec> read_relief_spec(const nlohmann::json& doc, std::vector<Error>& problems);

}  // namespace basso::pipeline::detail
