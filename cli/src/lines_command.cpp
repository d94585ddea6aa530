// `basso lines PICTURE|MODEL -o OUT [options]`: a picture → its cleaned line drawing (thesis
// §5.3), or a 3D model and a view → its visible occluding contours, creases and suggestive contours
// (mesh_lines.h), as OUT.png (ink black on white) and the strokes' closed outlines as OUT.svg (mm
// at the pitch, readable by `basso toolpath OUT.svg --strategy vcarve`). Exit 0, 2 for bad input,
// 3 when an output cannot be written.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "args.h"
#include "basso/core/image_io.h"
#include "basso/core/line_drawing.h"
#include "lines_mesh.h"
#include "mesh_cli.h"

namespace basso::cli {
namespace {

constexpr const char* kName = "lines";

ArgParser lines_parser() {
  ArgParser p(
      "basso lines PICTURE -o OUT [options]   (a 3D model: see basso lines MODEL.stl --help)",
      "Makes a line drawing of a picture (XDoG or Canny with hysteresis, then the clean-up\n"
      "of Wang 2011 §5.3.3: strokes at least --stroke-width-px wide, erosion then dilation,\n"
      "small components removed) and writes OUT.png and the strokes' outlines as OUT.svg.");
  p.positionals(1, 1)
      .alias("-o", "output")
      .option("output", "OUT", "output prefix: OUT.png and OUT.svg (also -o)")
      .option("detector", "D", "xdog (default) or canny")
      .option("sigma-px", "S", "Gaussian sigma, pixels (default 1)")
      .option("canny-low", "L",
              "canny: low hysteresis threshold, fraction of the largest gradient (default 0.08)")
      .option("canny-high", "H", "canny: high threshold (default 0.2)")
      .option("epsilon", "E", "xdog: ink threshold (default -0.01)")
      .option("stroke-width-px", "W", "strokes at least W pixels wide (default 3)")
      .option("open-passes", "N", "erosion 3x3 then dilation 5x5, N times (default 1)")
      .option("erode-px", "N", "erosion square side, odd (default 3)")
      .option("dilate-px", "N", "dilation square side, odd (default 5)")
      .option("min-area-px", "A", "remove strokes smaller than A pixels (default 30)")
      .option("pitch-mm", "P", "SVG scale: mm per pixel (default 0.1)")
      .option("max-megapixels", "N", "refuse pictures over N megapixels (default 64)");
  return p;
}

Result<LineDrawingOptions> options_from(const ParsedArgs& a) {
  LineDrawingOptions o;
  const std::string detector = a.get("detector").value_or("xdog");
  if (detector != "xdog" && detector != "canny")
    return bad_option("detector", "must be xdog or canny");
  o.detector = detector == "canny" ? LineDetector::canny : LineDetector::xdog;
  for (auto [name, out] : {std::pair{"sigma-px", &o.sigma_px},
                           {"canny-low", &o.canny_low},
                           {"canny-high", &o.canny_high},
                           {"epsilon", &o.epsilon}}) {
    auto v = a.number(name, *out);
    if (!v) return std::unexpected(v.error());
    *out = *v;
  }
  for (auto [name, out] : {std::pair{"stroke-width-px", &o.stroke_width_px},
                           {"open-passes", &o.open_passes},
                           {"erode-px", &o.erode_px},
                           {"dilate-px", &o.dilate_px},
                           {"min-area-px", &o.min_area_px}}) {
    auto v = a.integer(name, *out);
    if (!v) return std::unexpected(v.error());
    *out = *v;
  }
  if (auto ok = validate(o); !ok) {
    std::string flag = ok.error().field;
    for (char& c : flag) c = c == '_' ? '-' : c;
    return bad_option(flag, ok.error().message);
  }
  return o;
}

// Writes PREFIX.png and PREFIX.svg and prints what they hold.
Result<void> write_outputs(const std::string& prefix, const GrayImage& lines, double pitch_mm) {
  const auto traced = stroke_outlines(lines);
  if (!traced) return std::unexpected(traced.error());
  const auto& outlines = *traced;
  std::error_code ec;
  if (const auto dir = std::filesystem::path(prefix).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir, ec);
  if (auto ok = save_line_image(lines, prefix + ".png"); !ok) return ok;
  const std::string svg = stroke_outlines_svg(outlines, lines.rows, lines.cols, pitch_mm);
  std::ofstream out(prefix + ".svg", std::ios::binary);
  if (!out || !out.write(svg.data(), static_cast<std::streamsize>(svg.size())) || !out.flush())
    return fail(ErrorCode::io_error, "cannot write the SVG", prefix + ".svg");
  std::size_t points = 0;
  for (const auto& l : outlines) points += l.size();
  std::printf(
      "basso lines: wrote %s.png (%d x %d, strokes on %.1f %% of the picture) and %s.svg (%zu "
      "closed outlines, %zu points)\n",
      prefix.c_str(), lines.cols, lines.rows, 100.0 * stroke_fraction(lines), prefix.c_str(),
      outlines.size(), points);
  if (outlines.empty())
    std::fprintf(stderr, "basso lines: note: the drawing is empty (no stroke found)\n");
  return {};
}

std::string output_prefix(const ParsedArgs& a) {
  std::string prefix = a.get("output").value_or("");
  for (const char* ext : {".png", ".svg"})
    if (prefix.ends_with(ext)) prefix.resize(prefix.size() - 4);
  return prefix;
}

ArgParser mesh_lines_parser() {
  ArgParser p("basso lines MODEL -o OUT [options]   (MODEL: .stl, .obj, .ply or .off)",
              "Draws a 3D model seen along --view (orthographic, as `basso relief MODEL`): its\n"
              "visible occluding contours and boundaries, creases (dihedral angle over\n"
              "--crease-deg) and suggestive contours (DeCarlo et al. 2003), hidden lines removed\n"
              "with a z-buffer. Writes OUT.png and the strokes' outlines as OUT.svg.");
  p.positionals(1, 1).alias("-o", "output").option("output", "OUT", "output prefix (also -o)");
  add_mesh_line_options(p).option("max-megapixels", "N",
                                  "refuse drawings over N megapixels (default 64)");
  return p;
}

Result<void> run_mesh(const ParsedArgs& a) {
  const std::string prefix = output_prefix(a);
  if (prefix.empty()) return bad_option("output", "give the output prefix with -o OUT");
  auto job = mesh_line_job(a);
  if (!job) return std::unexpected(job.error());
  auto mp = a.number("max-megapixels", job->lines.max_megasamples);
  if (!mp) return std::unexpected(mp.error());
  if (!(*mp > 0)) return bad_option("max-megapixels", "must be > 0");
  job->lines.max_megasamples = *mp;
  auto drawing = draw_mesh_lines(*job);
  if (!drawing) return std::unexpected(drawing.error());
  const MeshLineDrawing& d = *drawing;
  std::printf(
      "model lines: %zu contour, %zu boundary, %zu crease, %zu suggestive found; %zu visible "
      "pieces drawn\n",
      d.found[0], d.found[1], d.found[2], d.found[3], d.segments.size());
  return write_outputs(prefix, d.lines, d.depth.pitch_mm);
}

Result<void> run(const ParsedArgs& a) {
  const std::string input = a.positional.front();
  const std::string prefix = output_prefix(a);
  if (prefix.empty()) return bad_option("output", "give the output prefix with -o OUT");
  auto options = options_from(a);
  if (!options) return std::unexpected(options.error());
  auto pitch = a.number("pitch-mm", 0.1);
  if (!pitch) return std::unexpected(pitch.error());
  if (!(*pitch > 0)) return bad_option("pitch-mm", "must be > 0");
  ImageLoadOptions load;
  auto mp = a.number("max-megapixels", load.max_megapixels);
  if (!mp) return std::unexpected(mp.error());
  load.max_megapixels = *mp;
  auto picture = load_gray_image(input, load);
  if (!picture) return std::unexpected(picture.error());
  auto lines = line_drawing(*picture, *options);
  if (!lines) return std::unexpected(lines.error());
  return write_outputs(prefix, *lines, *pitch);
  return {};
}

}  // namespace

int run_lines(std::span<const std::string> args) {
  if (is_mesh_input(args)) {
    auto parsed = mesh_lines_parser().parse_or_help(args, kName);
    if (!parsed) return parsed.error();
    if (auto done = run_mesh(*parsed); !done) return report_error(kName, done.error());
    return 0;
  }
  auto parsed = lines_parser().parse_or_help(args, kName);
  if (!parsed) return parsed.error();
  if (auto done = run(*parsed); !done) return report_error(kName, done.error());
  return 0;
}

}  // namespace basso::cli
