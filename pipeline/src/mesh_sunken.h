#pragma once
// Private to mesh_relief_stage: the sunken kinds of a mesh job (MeshSunkenSpec).
#include "basso/pipeline/stages.h"

namespace basso::pipeline::detail {

// The sunken relief of a cleaned mesh: its line drawing through the spec's view, engraved
// (sunken-lines) or under the smooth sunken relief of its z-buffer (sunken). `result.field` in
// [−depth_mm, 0], background exactly 0. Errors: core's (bad_format "the view sees nothing",
// too_large, cancelled) and bad_format "the line drawing is empty" for sunken-lines.
Result<MeshReliefResult> make_mesh_sunken(const Mesh& mesh, const MeshSunkenSpec& spec,
                                          double max_megasamples, const CancelToken& cancel,
                                          MeshSunkenReport& report);

}  // namespace basso::pipeline::detail
