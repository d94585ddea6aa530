#pragma once
// The job document from a JSON value the caller already holds (the daemon merges form fields into
// the spec before reading it), so the text is parsed once. The adapter for layers that use
// nlohmann themselves; nothing else in pipeline's headers names the JSON library.

#include <nlohmann/json_fwd.hpp>

#include "basso/pipeline/job_document.h"

namespace basso::pipeline {

// As parse_job_document, on a parsed value.
Result<JobDocument> job_document_from_json(const nlohmann::json& document,
                                           const DocumentOptions& options);

}  // namespace basso::pipeline
