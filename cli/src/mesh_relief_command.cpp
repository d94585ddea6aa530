// `basso relief MODEL.stl|obj|ply|off -o OUT_PREFIX [options]`: a 3D model → bas or high relief by
// 3D unsharp masking (Wang 2011 ch. 4; core/include/basso/core/mesh_relief.h). The same outputs
// as for pictures: OUT_PREFIX.png + .json, and on request OUT_PREFIX.stl and -preview.png. Exit 0
// on success, 2 for bad input, 3 when an output cannot be written, 1 for an internal failure.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "args.h"
#include "basso/base/parallel.h"
#include "basso/core/heightmap_io.h"
#include "basso/core/mesh_io.h"
#include "basso/core/mesh_relief.h"
#include "basso/core/mesh_repair.h"
#include "basso/core/shaded_preview.h"
#include "basso/core/stl_export.h"
#include "mesh_cli.h"
#include "model_options.h"

namespace basso::cli {
namespace {

constexpr const char* kName = "relief";

ArgParser mesh_relief_parser() {
  ArgParser p(
      "basso relief MODEL -o OUT_PREFIX [options]   (MODEL: .stl, .obj, .ply or .off)",
      "Turns a 3D model into a bas or high relief by 3D unsharp masking (Wang 2011, ch. 4):\n"
      "cotangent-Laplacian smoothing, X' = X + lambda (X - X_smooth), an orthographic z-buffer\n"
      "along the view, then h' = SF sgn(h) a^(1-beta) |h|^beta. Writes OUT_PREFIX.png (16-bit)\n"
      "with OUT_PREFIX.json, and with --stl / --preview OUT_PREFIX.stl and "
      "OUT_PREFIX-preview.png.\n"
      "Heights: 0 = stock top, the relief spans [-depth, 0] mm; the background is at -depth.");
  add_size_options(p, "relief");
  add_view_options(p, "relief");
  add_model_load_options(p);
  p.positionals(1, 1)
      .alias("-o", "output")
      .option("output", "OUT_PREFIX", "output path prefix (also -o); folders are created")
      .option("kind", "KIND", "bas (default, SF 0.02) or high (SF 0.6)")
      .option("method", "METHOD",
              "unsharp (default, 3D unsharp masking) or gradient (z-buffer as a depth map)")
      .option("depth-mm", "D", "relief depth in mm (instead of --sf)")
      .option("sf", "SF", "relief depth as a fraction of the model's depth (bas 0.02, high 0.6)")
      .option("lambda", "L", "3D unsharp-mask strength, [0, 10] (default 0.2)")
      .option("smoothing", "S", "smoothing time in squared mean edge lengths (default 8)")
      .option("beta", "B", "height compression exponent, (0, 1] (default 0.9; 1 = linear)")
      .option("a", "A", "compression threshold as a fraction of the height range (default 0.1)")
      .option("base-mm", "B", "STL base thickness under the deepest point, mm (default 2)")
      .option("threads", "N", "worker threads, 0 = all cores (default 0)")
      .flag("repair", "repair the model first with CGAL (orient, stitch, fill holes)")
      .flag("stl", "also write OUT_PREFIX.stl (closed solid with side walls and base)")
      .flag("preview", "also write OUT_PREFIX-preview.png (shaded, light from the upper left)");
  return p;
}

struct MeshJob {
  std::string input, prefix;
  MeshReliefOptions relief;
  MeshLoadOptions load;
  StlOptions stl;
  bool write_stl = false, write_preview = false, repair = false;
};

Result<MeshJob> job_from_args(const ParsedArgs& a) {
  MeshJob job;
  job.input = a.positional[0];
  job.prefix = a.get("output").value_or("");
  if (job.prefix.empty()) return bad_option("output", "give the output prefix with -o OUT_PREFIX");
  if (job.prefix.ends_with(".png")) job.prefix.resize(job.prefix.size() - 4);
  MeshReliefOptions& o = job.relief;
  for (auto read :
       {read_size_options(a, o.width_mm, o.height_mm, o.pitch_mm),
        read_view_options(a, o.view, o.up), read_model_load_options(a, job.load, o.clean)})
    if (!read) return std::unexpected(read.error());
  const std::string kind = a.get("kind").value_or("bas");
  if (kind != "bas" && kind != "high")
    return bad_option("kind", "'" + kind + "' is not a kind (bas or high)");
  o.kind = kind == "bas" ? MeshReliefKind::bas : MeshReliefKind::high;
  const std::string method = a.get("method").value_or("unsharp");
  if (method != "unsharp" && method != "gradient")
    return bad_option("method", "'" + method + "' is not a method (unsharp or gradient)");
  o.method = method == "unsharp" ? MeshReliefMethod::unsharp : MeshReliefMethod::gradient;
  const std::pair<const char*, double*> numbers[] = {{"depth-mm", &o.depth_mm},
                                                     {"sf", &o.sf},
                                                     {"lambda", &o.lambda},
                                                     {"smoothing", &o.smoothing},
                                                     {"beta", &o.beta},
                                                     {"a", &o.a},
                                                     {"base-mm", &job.stl.base_thickness_mm}};
  for (const auto& [name, out] : numbers) {
    auto v = a.number(name, *out);
    if (!v) return std::unexpected(v.error());
    *out = *v;
  }
  auto threads = a.integer("threads", 0);
  if (!threads) return std::unexpected(threads.error());
  o.threads = *threads;
  if (!(job.stl.base_thickness_mm > 0 && job.stl.base_thickness_mm <= 10000))
    return bad_option("base-mm", "must be in (0, 10000] mm");
  if (auto v = validate(o); !v) {
    Error e = v.error();
    std::string name = e.field;
    for (char& ch : name)
      if (ch == '_') ch = '-';
    e.field = "--" + name;
    return std::unexpected(e);
  }
  job.write_stl = a.has("stl");
  job.write_preview = a.has("preview");
  job.repair = a.has("repair");
  return job;
}

int run_job(const MeshJob& job) {
  const auto start = std::chrono::steady_clock::now();
  // --threads for every stage (the weld and the PNG rows too), 0 = every core.
  const ThreadExecutor executor(job.relief.threads);
  const ExecutorScope scope(executor);
  auto mesh = load_mesh(job.input, job.load);
  if (!mesh) return report_error(kName, mesh.error());
  if (job.repair) {
    auto welded = clean_mesh(*mesh, job.input, job.relief.clean);
    if (!welded) return report_error(kName, welded.error());
    MeshRepairReport rr;
    auto repaired = repair_mesh(welded->mesh, {}, &rr);
    if (!repaired) return report_error(kName, repaired.error());
    std::cout << "repair: " << rr.holes_filled << " holes filled, " << rr.stitched
              << " edges stitched, " << rr.self_intersections
              << " self-intersecting triangle pairs\n";
    *mesh = std::move(*repaired);
  }
  auto clean = clean_mesh(*mesh, job.input, job.relief.clean);
  if (!clean) return report_error(kName, clean.error());
  auto relief = make_mesh_relief(clean->mesh, job.relief);
  if (!relief) {
    Error e = relief.error();
    if (e.file.empty()) e.file = job.input;
    return report_error(kName, e);
  }
  const std::filesystem::path parent = std::filesystem::path(job.prefix).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (ec)
    return report_error(kName, Error{ErrorCode::io_error,
                                     "cannot create the folder: " + ec.message(), parent.string()});
  const Heightfield& field = relief->field;
  std::vector<std::pair<std::string, std::string>> written;
  const std::string heightmap = job.prefix + ".png";
  if (auto ok = save_heightmap(field, heightmap); !ok) return report_error(kName, ok.error());
  written.emplace_back(heightmap, "heightmap, 16-bit PNG");
  written.emplace_back(heightmap_sidecar_path(heightmap),
                       "heightmap scale (pitch, z range, origin)");
  if (job.write_stl) {
    auto stl = write_stl(field, job.prefix + ".stl", job.stl);
    if (!stl) return report_error(kName, stl.error());
    written.emplace_back(job.prefix + ".stl",
                         "binary STL solid, " + std::to_string(stl->triangles) + " triangles");
  }
  if (job.write_preview) {
    auto preview = write_shaded_preview(field, job.prefix + "-preview.png");
    if (!preview) return report_error(kName, preview.error());
    written.emplace_back(job.prefix + "-preview.png", "shaded preview, 8-bit PNG");
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  print_written("relief", written);
  const MeshReport& r = clean->report;
  char line[512];
  std::snprintf(line, sizeof line,
                "model: %llu triangles, %llu vertices (%llu welded, %llu zero-area triangles "
                "dropped), %llu boundary "
                "loops, %llu non-manifold edges\n"
                "relief %.2f x %.2f mm, depth %.3f mm (SF %.4g of the model's %.2f mm), %d x %d "
                "samples at %.4f mm "
                "pitch, %.2f s\n",
                static_cast<unsigned long long>(r.triangles),
                static_cast<unsigned long long>(r.vertices),
                static_cast<unsigned long long>(r.welded_vertices),
                static_cast<unsigned long long>(r.dropped_triangles),
                static_cast<unsigned long long>(r.boundary_loops),
                static_cast<unsigned long long>(r.non_manifold_edges), field.width_mm(),
                field.height_mm(), relief->depth_mm, relief->sf, relief->model_depth_mm, field.cols,
                field.rows, field.pitch_mm, seconds);
  std::cout << line;
  return 0;
}

}  // namespace

bool is_mesh_input(std::span<const std::string> args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "-o" || args[i] == "--output") {
      ++i;
      continue;
    }
    if (!args[i].starts_with("-") && mesh_format_from_name(args[i])) return true;
  }
  return false;
}

int run_mesh_relief(std::span<const std::string> args) {
  auto parsed = mesh_relief_parser().parse_or_help(args, kName);
  if (!parsed) return parsed.error();
  auto job = job_from_args(*parsed);
  if (!job) return report_error(kName, job.error());
  return run_job(*job);
}

}  // namespace basso::cli
