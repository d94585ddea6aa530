// `basso relief MODEL -o OUT --kind sunken-lines|sunken [options]`: the sunken reliefs of a 3D
// model (thesis ch. 5) from its line drawing (mesh_lines.h) through the same view as the mesh
// relief: engraved lines z = −depth·L (§5.4) or the smooth sunken relief of the z-buffer with the
// drawing as line term (§5.5). Writes OUT.png + OUT.json (and OUT-preview.png with --preview).
// Background exactly 0, everything <= 0. Exit 0, 2 for bad input, 3 for unwritable outputs.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "basso/core/heightmap_io.h"
#include "basso/core/shaded_preview.h"
#include "basso/core/sunken_relief.h"
#include "lines_mesh.h"
#include "relief_sunken.h"

namespace basso::cli {
namespace {

constexpr const char* kName = "relief";

ArgParser mesh_sunken_parser() {
  ArgParser p(
      "basso relief MODEL -o OUT_PREFIX --kind sunken-lines|sunken [options]",
      "Sunken relief of a 3D model (Wang 2011 ch. 5), carved below the stock top: its line\n"
      "drawing (visible contours, creases, suggestive contours; see `basso lines MODEL`)\n"
      "engraved --depth-mm deep (sunken-lines), or a smooth sunken relief of the model's depth\n"
      "along the view with the lines cut in (sunken). Writes OUT_PREFIX.png (16-bit) + .json.\n"
      "Heights: 0 = stock top (the background, uncut), the figure in [-depth, 0] mm.");
  p.positionals(1, 1)
      .alias("-o", "output")
      .option("output", "OUT_PREFIX", "output path prefix (also -o); folders are created")
      .option("kind", "KIND", "sunken-lines or sunken")
      .option("depth-mm", "D", "deepest cut in mm (default 2)")
      .flag("preview", "also write OUT_PREFIX-preview.png (shaded)");
  add_mesh_line_options(p);
  return p;
}

Result<Heightfield> sunken_of(ReliefKind kind, const MeshLineDrawing& d, double depth_mm,
                              int threads) {
  if (kind == ReliefKind::sunken_lines) {
    if (d.segments.empty())
      return fail(ErrorCode::bad_format,
                  "the line drawing is empty: no visible contour, crease or suggestive contour "
                  "from this view (try another --view or a lower --crease-deg)");
    return engraved_line_relief(d.lines, depth_mm, d.depth.pitch_mm);
  }
  SunkenReliefOptions so;
  so.depth_mm = depth_mm;
  so.threads = threads;
  so.log = [](int step, const SunkenEnergies& e) {
    std::printf("  outer step %d: E = %.6g (depth %.4g, shading %.4g, line %.4g)\n", step, e.total,
                e.depth, e.shading, e.line);
  };
  auto relief = smooth_sunken_relief(d.depth, d.lines, so);
  if (!relief) return std::unexpected(relief.error());
  return std::move(relief->relief);
}

Result<void> run(const ParsedArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  std::string prefix = a.get("output").value_or("");
  if (prefix.ends_with(".png")) prefix.resize(prefix.size() - 4);
  if (prefix.empty()) {
    Error e{ErrorCode::invalid_argument, "give the output prefix with -o OUT_PREFIX"};
    e.field = "--output";
    return std::unexpected(e);
  }
  auto kind = relief_kind_from(a.get("kind").value_or(""));
  if (!kind) return std::unexpected(kind.error());
  auto depth = a.number("depth-mm", 2.0);
  if (!depth) return std::unexpected(depth.error());
  if (!(*depth > 0 && *depth <= 1000)) {
    Error e{ErrorCode::invalid_argument, "must be in (0, 1000] mm"};
    e.field = "--depth-mm";
    return std::unexpected(e);
  }
  auto job = mesh_line_job(a);
  if (!job) return std::unexpected(job.error());
  auto drawing = draw_mesh_lines(*job);
  if (!drawing) return std::unexpected(drawing.error());
  auto field = sunken_of(*kind, *drawing, *depth, job->lines.threads);
  if (!field) {
    Error e = field.error();
    if (e.file.empty()) e.file = job->input;
    return std::unexpected(e);
  }
  std::error_code ec;
  if (const auto dir = std::filesystem::path(prefix).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir, ec);
  if (auto ok = save_heightmap(*field, prefix + ".png"); !ok) return ok;
  if (a.has("preview"))
    if (auto ok = write_shaded_preview(*field, prefix + "-preview.png"); !ok)
      return std::unexpected(ok.error());
  const HeightRange range = height_range(*field);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "basso relief: wrote %s.png (+ .json%s): %s relief %.2f x %.2f mm, z %.3f .. %.3f mm, %d x "
      "%d samples at %.4f mm pitch, %zu visible line pieces, %.2f s\n",
      prefix.c_str(), a.has("preview") ? ", -preview.png" : "",
      *kind == ReliefKind::sunken ? "smooth sunken" : "sunken-lines", field->width_mm(),
      field->height_mm(), range.min, range.max, field->cols, field->rows, field->pitch_mm,
      drawing->segments.size(), seconds);
  return {};
}

}  // namespace

bool asks_sunken_kind(std::span<const std::string> args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string value;
    if (args[i] == "--kind" && i + 1 < args.size())
      value = args[i + 1];
    else if (args[i].starts_with("--kind="))
      value = args[i].substr(7);
    if (value == "sunken" || value == "sunken-lines") return true;
  }
  return false;
}

int run_mesh_sunken(std::span<const std::string> args) {
  auto parsed = mesh_sunken_parser().parse_or_help(args, kName);
  if (!parsed) return parsed.error();
  if (auto done = run(*parsed); !done) return report_error(kName, done.error());
  return 0;
}

}  // namespace basso::cli
