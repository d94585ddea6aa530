// Shared mesh line-drawing options of `basso lines MODEL` and the sunken mesh reliefs.
#include "lines_mesh.h"

#include "model_options.h"

namespace basso::cli {
namespace {

// "crease_angle_deg" → "--crease-deg" and the like: the option a core field came from.
std::string option_of(const std::string& field) {
  if (field == "crease_angle_deg") return "--crease-deg";
  if (field == "contours") return "--no-contours";
  std::string name = field;
  for (char& c : name) c = c == '_' ? '-' : c;
  return "--" + name;
}

}  // namespace

ArgParser& add_mesh_line_options(ArgParser& p) {
  add_view_options(p, "drawing");
  add_size_options(p, "drawing");
  add_model_load_options(p);
  return p.option("crease-deg", "A", "dihedral angle above which an edge is a crease (default 60)")
      .option("suggestive-threshold", "T",
              "keep suggestive contours where D_w k_r > T / diagonal^2 (default 1)")
      .option("smoothing-passes", "N", "Laplacian smoothing passes first (default 0)")
      .option("stroke-width-px", "W", "stroke width in pixels (default 3)")
      .option("threads", "N", "worker threads, 0 = all cores (default 0)")
      .flag("no-contours", "leave out occluding contours and boundaries")
      .flag("no-creases", "leave out creases")
      .flag("no-suggestive", "leave out suggestive contours");
}

Result<MeshLineJob> mesh_line_job(const ParsedArgs& a) {
  MeshLineJob job;
  job.input = a.positional.front();
  MeshLineOptions& o = job.lines;
  for (auto read :
       {read_size_options(a, o.width_mm, o.height_mm, o.pitch_mm),
        read_view_options(a, o.view, o.up), read_model_load_options(a, job.load, job.clean)})
    if (!read) return std::unexpected(read.error());
  const std::pair<const char*, double*> numbers[] = {
      {"crease-deg", &o.crease_angle_deg},
      {"suggestive-threshold", &o.suggestive_threshold},
      {"stroke-width-px", &o.stroke_width_px}};
  for (const auto& [name, out] : numbers) {
    auto v = a.number(name, *out);
    if (!v) return std::unexpected(v.error());
    *out = *v;
  }
  for (auto [name, out] :
       {std::pair{"smoothing-passes", &o.smoothing_passes}, {"threads", &o.threads}}) {
    auto v = a.integer(name, *out);
    if (!v) return std::unexpected(v.error());
    *out = *v;
  }
  o.contours = !a.has("no-contours");
  o.creases = !a.has("no-creases");
  o.suggestive = !a.has("no-suggestive");
  if (auto v = validate(o); !v) {
    Error e = v.error();
    e.field = option_of(e.field);
    return std::unexpected(e);
  }
  return job;
}

Result<MeshLineDrawing> draw_mesh_lines(const MeshLineJob& job) {
  auto mesh = load_mesh(job.input, job.load);
  if (!mesh) return std::unexpected(mesh.error());
  auto clean = clean_mesh(*mesh, job.input, job.clean);
  if (!clean) return std::unexpected(clean.error());
  auto drawing = mesh_line_drawing(clean->mesh, job.lines);
  if (!drawing) {
    Error e = drawing.error();
    if (e.file.empty()) e.file = job.input;
    return std::unexpected(e);
  }
  return drawing;
}

bool is_mesh_path(const std::string& path) { return mesh_format_from_name(path).has_value(); }

}  // namespace basso::cli
