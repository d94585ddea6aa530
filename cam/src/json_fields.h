#pragma once
// Private: base's JSON field reader (basso/base/json_fields.h) under cam's detail names, for the
// machine profile, the tool objects (tool library and job spec) and the job spec.

#include "basso/base/json_fields.h"

namespace basso::cam::detail {

using json_fields::add_problem;
using json_fields::field_path;
using json_fields::read_axes;
using json_fields::read_bool;
using json_fields::read_int;
using json_fields::read_number;
using json_fields::read_string;
using json_fields::unknown_keys;

}  // namespace basso::cam::detail
