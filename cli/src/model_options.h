#pragma once
// The options of every command that reads a 3D model (`basso relief MODEL`, `basso lines MODEL`,
// `basso mesh-info`), declared once with one help text and read once with one set of checks.

#include <optional>
#include <string_view>

#include "args.h"
#include "basso/core/mesh_clean.h"
#include "basso/core/mesh_io.h"
#include "basso/core/zbuffer.h"

namespace basso::cli {

// --weld-tolerance T (a fraction of the bounding-box diagonal, [0, 0.01]) and --max-triangles N.
ArgParser& add_model_load_options(ArgParser& parser);
Result<void> read_model_load_options(const ParsedArgs& args, MeshLoadOptions& load,
                                     MeshCleanOptions& clean);

// --view DIR and --up DIR (+z, -x, ... or AZ,EL degrees); `what` is "relief" or "drawing".
ArgParser& add_view_options(ArgParser& parser, std::string_view what);
Result<void> read_view_options(const ParsedArgs& args, Vec3d& view, std::optional<Vec3d>& up);

// --width-mm W or --height-mm H (not both) and --pitch-mm P; `what` as above. Reading sets
// width to 0 when only the height is given (the options' convention for "fit the height").
ArgParser& add_size_options(ArgParser& parser, std::string_view what);
Result<void> read_size_options(const ParsedArgs& args, double& width_mm, double& height_mm,
                               double& pitch_mm);

}  // namespace basso::cli
