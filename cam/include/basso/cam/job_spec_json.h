#pragma once
// The job spec from a JSON value the caller already holds, for documents that wrap the spec with
// keys of their own (pipeline's JobDocument): the text is parsed once. The adapter for layers that
// use nlohmann themselves; nothing else in cam's headers names the JSON library.

#include <span>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "basso/cam/job_spec.h"

namespace basso::cam {

// As parse_job_spec on text. `set_aside`: top-level keys of the wrapping document, neither read
// nor reported as unknown.
Result<JobSpec> parse_job_spec(const nlohmann::json& spec, const ToolLibrary& library,
                               const std::string& source, std::vector<Error>* problems,
                               std::span<const std::string_view> set_aside);

}  // namespace basso::cam
