// `basso relief INPUT -o OUT_PREFIX [options]`: picture or depth map → bas relief heightmap
// (OUT_PREFIX.png + OUT_PREFIX.json), and on request a binary STL solid (OUT_PREFIX.stl) and a
// shaded preview (OUT_PREFIX-preview.png). Exit 0 on success, 2 for bad input, 3 when an output
// cannot be written, 1 for an internal failure.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "args.h"
#include "basso/cam/relief_tool.h"
#include "basso/cam/tool_library.h"
#include "basso/core/bas_relief.h"
#include "basso/core/heightmap_io.h"
#include "basso/core/image_io.h"
#include "basso/core/relief_from_picture.h"
#include "basso/core/resample.h"
#include "basso/core/shaded_preview.h"
#include "basso/core/stl_export.h"
#include "mesh_cli.h"
#include "model_options.h"
#include "relief_sunken.h"

namespace basso::cli {
namespace {

constexpr const char* kName = "relief";
constexpr double kDefaultWidthMm = 100.0;

ArgParser relief_parser() {
  ArgParser p(
      "basso relief INPUT -o OUT_PREFIX [options]",
      "Turns a picture (PNG, JPEG, TIFF, BMP; 8/16-bit; alpha = background) or a depth map\n"
      "into a bas relief with the gradient-domain method of Wang 2011, ch. 3. Writes the\n"
      "heightmap OUT_PREFIX.png (16-bit) with its scale in OUT_PREFIX.json, and with --stl\n"
      "and --preview a binary STL solid OUT_PREFIX.stl and a shaded OUT_PREFIX-preview.png.\n"
      "Heights: 0 = stock top, the relief spans [-depth, 0] mm. A 3D model (.stl, .obj, .ply,\n"
      ".off) takes the mesh options instead: see `basso relief MODEL.stl --help`.");
  add_size_options(p, "relief");
  p.positionals(1, 1)
      .alias("-o", "output")
      .option("output", "OUT_PREFIX", "output path prefix (also -o); folders are created")
      .option("mode", "MODE",
              "gradient (default), linear (gray level to depth) or depth (depth map)")
      .option("kind", "K",
              "bas (default), sunken-lines (lines engraved -depth deep) or sunken (--mode depth)")
      .option("depth-mm", "D", "relief depth in mm (default 5)")
      .option("base-mm", "B", "STL base thickness under the deepest point, mm (default 2)")
      .flag("invert", "dark is high (depth mode: dark is near)")
      .option("sigma-px", "S", "unsharp-mask Gaussian sigma, pixels (default 4)")
      .option("lambda", "L", "unsharp-mask strength (default 8)")
      .option("alpha-ratio", "A", "attenuation knee as a fraction of mean |G| (default 1)")
      .option("beta", "B", "attenuation exponent, (0, 1] (default 0.9)")
      .option("gamma", "G", "gamma of the normalised relief (default 1; the thesis uses 2.5)")
      .option("tool", "NAME",
              "finishing tool (ball or tapered ball) from the tool library: detail\n"
              "narrower than its ball is not given depth it cannot carve")
      .option("tools", "TOOLS.json",
              "tool library for --tool (default: $BASSO_TOOLS, ./config/tools.json)")
      .flag("thesis",
            "Wang 2011's own settings (min/max scaling, alpha 0.1, gamma 2.5, no noise handling)")
      .option("silhouette", "T",
              "depth mode: gradients above T are cut as silhouettes (default 0.05)")
      .flag("bilateral", "full 2-D bilateral pre-smoothing instead of the separable one")
      .flag("no-edge-presmooth", "gradient mode: no separable bilateral pre-smoothing")
      .option("bilateral-sigma-space-px", "S",
              "bilateral pre-smoothing reach, grid samples, (0, 50] (default 6)")
      .option("bilateral-sigma-gray", "R",
              "bilateral pre-smoothing: gray difference still smoothed across (default 0.1)")
      .option("presmooth-px", "S",
              "Gaussian pre-smoothing, picture pixels, [0, 20], 0 = off (default 0.65)")
      .option("noise-floor-factor", "K",
              "gradients near K x the measured noise fade out, [0, 100] (default 0 = off)")
      .option("noise-threshold", "E", "gradients below E per pixel are flat (default 1e-5)")
      .flag("boost-weak-gradients", "boost slopes below the knee as the thesis does")
      .option("base-gain", "G",
              "share of the broad forms kept, [0, 1]; smaller = more depth for detail (default 1)")
      .option("base-sigma-px", "S", "scale of those broad forms, pixels, (0, 1000] (default 32)")
      .option("tail-percent", "T",
              "robust depth scaling: % of samples in each soft tail, (0, 25) (default 14)")
      .flag("min-max", "scale by the extremes (the thesis) instead of robust percentiles")
      .flag("no-deblock", "decode JPEG pictures without smoothing their 8x8 block edges")
      .option("threads", "N", "worker threads, 0 = all cores (default 0)")
      .option("max-megapixels", "N", "refuse pictures over N megapixels (default 64)")
      .flag("stl", "also write OUT_PREFIX.stl (closed solid with side walls and base)")
      .flag("preview", "also write OUT_PREFIX-preview.png (shaded, light from the upper left)")
      .option("light-azimuth-deg", "AZ", "preview light azimuth, clockwise from up (default 315)")
      .option("light-elevation-deg", "EL", "preview light elevation, (0, 90] (default 45)");
  return p;
}

// A number option that must be finite and > 0 (or >= 0 with allow_zero).
Result<double> positive(const ParsedArgs& a, const std::string& name, double fallback,
                        bool allow_zero = false) {
  if (!a.has(name)) return fallback;
  auto v = a.number(name, fallback);
  if (!v) return v;
  if (*v < 0 || (!allow_zero && *v == 0))
    return bad_option(name, "must be " + std::string(allow_zero ? ">= 0" : "> 0") + " (got " +
                                a.get(name).value_or("?") + ")");
  return v;
}

struct ReliefJob {
  std::string input, prefix;
  GridRequest grid;
  BasReliefOptions relief;
  ImageLoadOptions image;
  StlOptions stl;
  ShadeOptions shade;
  bool write_stl = false, write_preview = false;
  ReliefKind kind = ReliefKind::bas;  // sunken kinds: background 0, figure below (relief_sunken.h)
};

Result<ReliefMode> parse_mode(const ParsedArgs& a) {
  const std::string mode = a.get("mode").value_or("gradient");
  if (mode == "gradient") return ReliefMode::gradient;
  if (mode == "linear") return ReliefMode::linear;
  if (mode == "depth") return ReliefMode::depth;
  return bad_option("mode", "'" + mode + "' is not a mode (gradient, linear or depth)");
}

// --tool NAME from the library: the radius of its ball tip (the tool-aware relief's limit).
Result<double> tool_radius(const ParsedArgs& a) {
  auto library = cam::load_tool_library(a.get("tools").value_or(cam::default_tool_library_path()));
  if (!library) {
    Error e = library.error();
    if (e.code == ErrorCode::file_not_found && !a.has("tools"))
      e.message += " (give --tools FILE or set BASSO_TOOLS; basso ships config/tools.json)";
    return std::unexpected(std::move(e));
  }
  const std::string name = a.get("tool").value_or("");
  const cam::Tool* tool = library->find(name);
  if (tool == nullptr)
    return bad_option("tool",
                      "no tool '" + name + "' in the library (it has " + library->names() + ")");
  const auto radius = cam::ball_tip_radius_mm(*tool);
  if (!radius)
    return bad_option("tool",
                      "'" + name + "' is a " + std::string(cam::to_string(tool->kind)) +
                          " tool: a tool-aware relief needs a ball or tapered-ball finishing tool");
  return *radius;
}

Result<ReliefJob> job_from_args(const ParsedArgs& a) {
  ReliefJob job;
  job.input = a.positional[0];
  job.prefix = a.get("output").value_or("");
  if (job.prefix.empty()) return bad_option("output", "give the output prefix with -o OUT_PREFIX");
  if (job.prefix.ends_with(".png")) job.prefix.resize(job.prefix.size() - 4);
  if (a.has("width-mm") && a.has("height-mm"))
    return bad_option("height-mm", "give --width-mm or --height-mm, not both");

  auto mode = parse_mode(a);
  if (!mode) return std::unexpected(mode.error());
  if (a.has("thesis")) job.relief = wang2011_options(*mode);
  job.relief.mode = *mode;
  auto kind = relief_kind_from(a.get("kind").value_or("bas"));
  if (!kind) return std::unexpected(kind.error());
  job.kind = *kind;
  job.relief.invert = a.has("invert");
  if (a.has("bilateral")) job.relief.bilateral = true;
  if (a.has("no-edge-presmooth")) job.relief.edge_presmooth = false;
  if (a.has("boost-weak-gradients")) job.relief.boost_weak_gradients = true;
  if (a.has("no-deblock")) job.image.jpeg_deblock = false;
  if (a.has("min-max")) job.relief.scaling = DepthScaling::min_max;
  struct NumberOption {
    const char* name;
    double* out;
    bool allow_zero;
  };
  const bool by_height = a.has("height-mm");
  double width = by_height ? 0.0 : kDefaultWidthMm, height = 0.0;
  const NumberOption numbers[] = {
      {"width-mm", &width, false},
      {"height-mm", &height, false},
      {"pitch-mm", &job.grid.pitch_mm, false},
      {"depth-mm", &job.relief.depth_mm, false},
      {"base-mm", &job.stl.base_thickness_mm, false},
      {"sigma-px", &job.relief.sigma_px, false},
      {"lambda", &job.relief.lambda, true},
      {"alpha-ratio", &job.relief.alpha_ratio, false},
      {"beta", &job.relief.beta, false},
      {"gamma", &job.relief.gamma, false},
      {"silhouette", &job.relief.silhouette_threshold, false},
      {"presmooth-px", &job.relief.presmooth_sigma_px, true},
      {"tail-percent", &job.relief.tail_percent, false},
      {"bilateral-sigma-space-px", &job.relief.bilateral_sigma_space_px, false},
      {"bilateral-sigma-gray", &job.relief.bilateral_sigma_gray, false},
      {"noise-floor-factor", &job.relief.noise_floor_factor, true},
      {"noise-threshold", &job.relief.noise_threshold, false},
      {"base-gain", &job.relief.base_gain, true},
      {"base-sigma-px", &job.relief.base_sigma_px, false},
      {"max-megapixels", &job.image.max_megapixels, false},
      {"light-elevation-deg", &job.shade.elevation_deg, false},
  };
  for (const auto& n : numbers) {
    auto v = positive(a, n.name, *n.out, n.allow_zero);
    if (!v) return std::unexpected(v.error());
    *n.out = *v;
  }
  // Checked here too so that a bad value fails before any output is written.
  if (job.shade.elevation_deg > 90)
    return bad_option("light-elevation-deg", "must be in (0, 90] degrees");
  if (job.stl.base_thickness_mm > 10000) return bad_option("base-mm", "must be in (0, 10000] mm");
  auto azimuth = a.number("light-azimuth-deg", job.shade.azimuth_deg);
  if (!azimuth) return std::unexpected(azimuth.error());
  job.shade.azimuth_deg = *azimuth;
  auto threads = a.integer("threads", 0);
  if (!threads) return std::unexpected(threads.error());
  job.relief.threads = *threads;
  job.grid.width_mm = by_height ? 0.0 : width;
  job.grid.height_mm = by_height ? height : 0.0;
  if (a.has("tool")) {
    auto radius = tool_radius(a);
    if (!radius) return std::unexpected(radius.error());
    job.relief.tool_radius_mm = *radius;
  } else if (a.has("tools")) {
    return bad_option("tools", "--tools only names the library for --tool NAME");
  }
  job.write_stl = a.has("stl");
  job.write_preview = a.has("preview");
  return job;
}

// Library option errors name struct fields ("sigma_px"); the CLI user knows "--sigma-px".
Error as_cli_error(Error e) {
  static const std::pair<const char*, const char*> names[] = {
      {"silhouette_threshold", "silhouette"},
      {"base_thickness_mm", "base-mm"},
      {"max_megapixels", "max-megapixels"},
      {"elevation_deg", "light-elevation-deg"},
      {"presmooth_sigma_px", "presmooth-px"}};
  if (!e.field.empty() && !e.field.starts_with("--")) {
    // "sigma_px is 200, must be in (0, 100]" → "must be in (0, 100] (got 200)", as the CLI's own.
    const std::string prefix = e.field + " is ";
    const std::size_t must = e.message.find(", must be ");
    if (e.message.starts_with(prefix) && must != std::string::npos)
      e.message = e.message.substr(must + 2) + " (got " +
                  e.message.substr(prefix.size(), must - prefix.size()) + ")";
    std::string name = e.field;
    for (const auto& [field, option] : names)
      if (name == field) name = option;
    for (char& ch : name)
      if (ch == '_') ch = '-';
    e.field = "--" + name;
  }
  return e;
}

int run_job(const ReliefJob& job) {
  const auto start = std::chrono::steady_clock::now();
  auto picture = load_gray_image(job.input, job.image);
  if (!picture) return report_error(kName, picture.error());
  ReliefMaker maker;
  if (job.kind != ReliefKind::bas)
    maker = [&job](const GrayImage& samples, const BasReliefOptions& options) {
      return make_sunken(job.kind, samples, options);
    };
  auto relief = relief_from_picture(*picture, job.grid, job.relief, {}, maker);
  if (!relief) return report_error(kName, as_cli_error(relief.error()));
  // The relief's kept buffers and the picture are done with: the files below reuse their memory.
  release_relief_buffers();
  *picture = GrayImage{};

  const std::filesystem::path parent = std::filesystem::path(job.prefix).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (ec)
    return report_error(kName, Error{ErrorCode::io_error,
                                     "cannot create the folder: " + ec.message(), parent.string()});

  std::vector<std::pair<std::string, std::string>> written;
  const std::string heightmap = job.prefix + ".png";
  if (auto ok = save_heightmap(*relief, heightmap); !ok) return report_error(kName, ok.error());
  written.emplace_back(heightmap, "heightmap, 16-bit PNG");
  written.emplace_back(heightmap_sidecar_path(heightmap),
                       "heightmap scale (pitch, z range, origin)");
  if (job.write_stl) {
    auto stl = write_stl(*relief, job.prefix + ".stl", job.stl);
    if (!stl) return report_error(kName, as_cli_error(stl.error()));
    written.emplace_back(job.prefix + ".stl",
                         "binary STL solid, " + std::to_string(stl->triangles) + " triangles");
  }
  if (job.write_preview) {
    auto preview = write_shaded_preview(*relief, job.prefix + "-preview.png", job.shade);
    if (!preview) return report_error(kName, as_cli_error(preview.error()));
    written.emplace_back(job.prefix + "-preview.png", "shaded preview, 8-bit PNG");
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  print_written("relief", written);
  const HeightRange range = height_range(*relief);
  char line[256];
  std::snprintf(line, sizeof line,
                "relief %.2f x %.2f mm, depth %.3f mm (z %.3f .. %.3f), %d x %d samples at %.4f mm "
                "pitch, %.2f s\n",
                relief->width_mm(), relief->height_mm(), range.max - range.min, range.min,
                range.max, relief->cols, relief->rows, relief->pitch_mm, seconds);
  std::cout << line;
  return 0;
}

}  // namespace

int run_relief(std::span<const std::string> args) {
  if (is_mesh_input(args))
    return asks_sunken_kind(args) ? run_mesh_sunken(args) : run_mesh_relief(args);
  auto parsed = relief_parser().parse_or_help(args, kName);
  if (!parsed) return parsed.error();
  auto job = job_from_args(*parsed);
  if (!job) return report_error(kName, job.error());
  return run_job(*job);
}

}  // namespace basso::cli
