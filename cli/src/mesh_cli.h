#pragma once
// The mesh branch of `basso relief` (mesh_relief_command.cpp): relief_command.cpp hands its
// arguments over when the input is a 3D model.
#include <span>
#include <string>

namespace basso::cli {

// True when a positional argument (not the value of -o/--output) names a .stl/.obj/.ply/.off file.
bool is_mesh_input(std::span<const std::string> args);
int run_mesh_relief(std::span<const std::string> args);

}  // namespace basso::cli
