// Shared mesh line-drawing options of `basso lines MODEL` and the sunken mesh reliefs.
#include "lines_mesh.h"

namespace basso::cli {
namespace {

std::unexpected<Error> bad_option(const std::string& option, const std::string& message) {
  Error e{ErrorCode::invalid_argument, message};
  e.field = "--" + option;
  return std::unexpected(e);
}

Result<Vec3d> direction(const ParsedArgs& a, const char* name) {
  auto d = parse_view_direction(a.get(name).value_or(""), name);
  if (!d) return bad_option(name, d.error().message);
  return d;
}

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
  return p
      .option("view", "DIR",
              "view direction from the model to the viewer: +z (default), -x, ..., or AZ,EL deg")
      .option("up", "DIR", "up in the drawing (default +y for views near z, else +z)")
      .option("width-mm", "W", "drawing width of the model in mm (default 100 unless --height-mm)")
      .option("height-mm", "H", "drawing height of the model in mm (instead of --width-mm)")
      .option("pitch-mm", "P", "mm per pixel (default 0.1)")
      .option("crease-deg", "A", "dihedral angle above which an edge is a crease (default 60)")
      .option("suggestive-threshold", "T",
              "keep suggestive contours where D_w k_r > T / diagonal^2 (default 1)")
      .option("smoothing-passes", "N", "Laplacian smoothing passes first (default 0)")
      .option("stroke-width-px", "W", "stroke width in pixels (default 3)")
      .option("weld-tolerance", "T",
              "weld vertices closer than T x the bounding-box diagonal (default 1e-6)")
      .option("max-triangles", "N", "refuse models with more triangles (default 20000000)")
      .option("threads", "N", "worker threads, 0 = all cores (default 0)")
      .flag("no-contours", "leave out occluding contours and boundaries")
      .flag("no-creases", "leave out creases")
      .flag("no-suggestive", "leave out suggestive contours");
}

Result<MeshLineJob> mesh_line_job(const ParsedArgs& a) {
  MeshLineJob job;
  job.input = a.positional.front();
  MeshLineOptions& o = job.lines;
  if (a.has("width-mm") && a.has("height-mm"))
    return bad_option("height-mm", "give --width-mm or --height-mm, not both");
  if (a.has("height-mm")) o.width_mm = 0;
  const std::pair<const char*, double*> numbers[] = {
      {"width-mm", &o.width_mm},
      {"height-mm", &o.height_mm},
      {"pitch-mm", &o.pitch_mm},
      {"crease-deg", &o.crease_angle_deg},
      {"suggestive-threshold", &o.suggestive_threshold},
      {"stroke-width-px", &o.stroke_width_px},
      {"weld-tolerance", &job.clean.weld_tolerance}};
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
  if (a.has("view")) {
    auto v = direction(a, "view");
    if (!v) return std::unexpected(v.error());
    o.view = *v;
  }
  if (a.has("up")) {
    auto u = direction(a, "up");
    if (!u) return std::unexpected(u.error());
    o.up = *u;
  }
  o.contours = !a.has("no-contours");
  o.creases = !a.has("no-creases");
  o.suggestive = !a.has("no-suggestive");
  auto max_triangles = a.number("max-triangles", static_cast<double>(job.load.max_triangles));
  if (!max_triangles) return std::unexpected(max_triangles.error());
  if (*max_triangles < 1) return bad_option("max-triangles", "must be >= 1");
  job.load.max_triangles = static_cast<std::uint64_t>(*max_triangles);
  if (!(job.clean.weld_tolerance >= 0 && job.clean.weld_tolerance <= 1e-2))
    return bad_option("weld-tolerance", "must be in [0, 0.01] (a fraction of the diagonal)");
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
