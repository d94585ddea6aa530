#pragma once
// Line drawings of 3D models for the CLI (core/include/basso/core/mesh_lines.h): the options that
// `basso lines MODEL` and `basso relief MODEL --kind sunken-lines|sunken` share, and loading +
// cleaning + drawing in one step.
#include <string>

#include "args.h"
#include "basso/core/mesh_clean.h"
#include "basso/core/mesh_io.h"
#include "basso/core/mesh_lines.h"

namespace basso::cli {

// Adds the view, size and line options (--view, --up, --width-mm, --height-mm, --pitch-mm,
// --crease-deg, --no-contours, --no-creases, --no-suggestive, --suggestive-threshold,
// --smoothing-passes, --stroke-width-px, --weld-tolerance, --max-triangles, --threads).
ArgParser& add_mesh_line_options(ArgParser& parser);

struct MeshLineJob {
  std::string input;
  MeshLineOptions lines;
  MeshLoadOptions load;
  MeshCleanOptions clean;
};

// The job from parsed arguments; errors name the option (--crease-deg).
Result<MeshLineJob> mesh_line_job(const ParsedArgs& args);

// Loads, cleans and draws; errors name the file.
Result<MeshLineDrawing> draw_mesh_lines(const MeshLineJob& job);

// Case-insensitive .stl/.obj/.ply/.off.
bool is_mesh_path(const std::string& path);

}  // namespace basso::cli
