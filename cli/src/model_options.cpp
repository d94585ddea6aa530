#include "model_options.h"

#include <string>

namespace basso::cli {

ArgParser& add_model_load_options(ArgParser& p) {
  return p
      .option("weld-tolerance", "T",
              "weld vertices closer than T x the bounding-box diagonal (default 1e-6)")
      .option("max-triangles", "N", "refuse models with more triangles (default 20000000)");
}

Result<void> read_model_load_options(const ParsedArgs& a, MeshLoadOptions& load,
                                     MeshCleanOptions& clean) {
  auto tol = a.number("weld-tolerance", clean.weld_tolerance);
  if (!tol) return std::unexpected(tol.error());
  if (!(*tol >= 0 && *tol <= 1e-2))
    return bad_option("weld-tolerance",
                      "must be in [0, 0.01] (a fraction of the bounding-box diagonal)");
  clean.weld_tolerance = *tol;
  auto max_triangles = a.number("max-triangles", static_cast<double>(load.max_triangles));
  if (!max_triangles) return std::unexpected(max_triangles.error());
  if (!(*max_triangles >= 1 && *max_triangles <= 1e12))
    return bad_option("max-triangles", "must be in 1..1e12");
  load.max_triangles = static_cast<std::uint64_t>(*max_triangles);
  return {};
}

ArgParser& add_view_options(ArgParser& p, std::string_view what) {
  return p
      .option("view", "DIR",
              "view direction from the model to the viewer: +z (default), -z, +x, ..., or AZ,EL "
              "degrees")
      .option("up", "DIR",
              "up in the " + std::string(what) + " (default +y for views near z, else +z)");
}

Result<void> read_view_options(const ParsedArgs& a, Vec3d& view, std::optional<Vec3d>& up) {
  for (const char* name : {"view", "up"}) {
    if (!a.has(name)) continue;
    auto d = parse_view_direction(a.get(name).value_or(""), name);
    if (!d) return bad_option(name, d.error().message);
    if (name == std::string_view("view"))
      view = *d;
    else
      up = *d;
  }
  return {};
}

ArgParser& add_size_options(ArgParser& p, std::string_view what) {
  const std::string w(what);
  return p.option("width-mm", "W", w + " width in mm (default 100 unless --height-mm)")
      .option("height-mm", "H", w + " height in mm (instead of --width-mm)")
      .option("pitch-mm", "P", "distance between samples in mm (default 0.1)");
}

Result<void> read_size_options(const ParsedArgs& a, double& width, double& height, double& pitch) {
  if (a.has("width-mm") && a.has("height-mm"))
    return bad_option("height-mm", "give --width-mm or --height-mm, not both");
  if (a.has("height-mm")) width = 0;
  for (auto [name, out] :
       {std::pair{"width-mm", &width}, {"height-mm", &height}, {"pitch-mm", &pitch}}) {
    auto v = a.number(name, *out);
    if (!v) return std::unexpected(v.error());
    *out = *v;
  }
  return {};
}

}  // namespace basso::cli
