#pragma once
// Private: a Tool from a JSON object, collecting every problem with its field path.

#include <string>

#include <nlohmann/json.hpp>

#include "basso/cam/tool.h"
#include "json_fields.h"
#include "spec_problems.h"

namespace basso::cam::detail {

// Reads a tool object at JSON path `path` (e.g. "tools[2]" or "operations[0].tool"). `defaults`
// supplies fields the object omits (used for "extends a library tool"). Returns the tool even when
// problems were found; check `problems`.
Tool tool_from_json(const nlohmann::json& j, const std::string& path, const Tool& defaults,
                    std::vector<Error>& problems);

}  // namespace basso::cam::detail
