// `basso toolpath RELIEF.png --spec job.json -o out.nc`: a relief heightmap → toolpath → G-code.
// Without --spec, the single-operation flags (--tool, --strategy, --stepover-mm, ...) make the
// spec; either way it goes through the same validation as the daemon's (cam/job_spec.h). Prints a
// summary: operations, moves, cutting length, feed-only time, G-code bytes and lines. Exit 0 on
// success, 2 for bad input or an impossible job, 3 when the output cannot be written.
// --spec also takes the daemon's job document (docs/job-spec.md, "The daemon's document"): its
// daemon-only keys are type-checked as bassod checks them, then set aside with a note on stderr.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "args.h"
#include "basso/base/file_io.h"
#include "basso/cam/gcode/gcode_writer.h"
#include "basso/cam/job_spec.h"
#include "basso/cam/strategy/svg_path.h"
#include "basso/cam/tool_library.h"
#include "basso/cam/toolpath_summary.h"
#include "basso/core/heightmap_io.h"
#include "basso/pipeline/job_document.h"
#include "basso/pipeline/stages.h"

namespace basso::cli {
namespace {

constexpr const char* kName = "toolpath";

ArgParser toolpath_parser() {
  ArgParser p("basso toolpath RELIEF.png|OUTLINE.svg [--spec JOB.json] -o OUT.nc [options]",
              "Turns a relief heightmap (a 16-bit PNG with its .json sidecar, as `basso relief`\n"
              "writes; or any picture as a depth map with --depth-mm and --pitch-mm) into G-code.\n"
              "An SVG file (closed <path>s, mm) is an outline for --strategy vcarve.\n"
              "The job comes from --spec (docs/job-spec.md) or, for one operation, from the flags\n"
              "below. Writes OUT.nc and prints a summary.");
  p.positionals(1, 1)
      .option("output", "OUT.nc", "G-code file to write (also -o)")
      .alias("-o", "output")
      .option("spec", "JOB.json", "job spec (stock, operations, dialect); see docs/job-spec.md")
      .option("tools", "TOOLS.json", "tool library (default: $BASSO_TOOLS, ./config/tools.json)")
      .option("tool", "NAME", "library tool for the single operation (default ball3.175)")
      .option("strategy", "S",
              "raster-x (default), raster-y, raster-xy, rough, waterline or vcarve")
      .option("max-depth-mm", "D", "vcarve: deepest cut (default: as deep as the V-bit allows)")
      .option("clearing-tool", "NAME",
              "vcarve: flat end mill that clears the floor below max depth")
      .option("vcarve-method", "M", "vcarve: vector (default, along the medial axis) or raster")
      .option("stepover-mm", "S", "distance between passes (default: the tool's)")
      .option("scallop-mm", "H", "raster: stepover from a target scallop height")
      .option("stepdown-mm", "D", "rough/waterline: distance between levels (default 1)")
      .option("stock-to-leave-mm", "S", "allowance (default 0; 0.3 for rough)")
      .option("cut", "C", "zigzag (default), climb or conventional")
      .option("boundary", "B",
              "raster: stock (default, whole field) or relief (only near the mask's part)")
      .option("dialect", "D", "grbl (default) or linuxcnc; overrides the spec's")
      .option("tolerance-mm", "T", "chord tolerance (default 0.01)")
      .option("corner-split-rad", "R",
              "raster: split pass corners turning more than R rad (faster GRBL junctions, no arcs; "
              "0.15 suits $11 = 0.01; default 0: off)")
      .option("safe-z-mm", "Z", "retract height above the stock top (default 5)")
      .option("origin", "O", "X/Y zero: lower-left (default) or center")
      .option("z-zero", "Z", "Z zero: stock-top (default) or table (needs --stock-thickness-mm)")
      .option("stock-thickness-mm", "T", "stock thickness, for the depth check and --z-zero table")
      .flag("comments", "write (operation: tool) comments")
      .option("depth-mm", "D", "picture input without sidecar: relief depth (default 5)")
      .option("pitch-mm", "P", "picture input without sidecar: mm per pixel (default 0.1)")
      .flag("invert", "picture input without sidecar: dark is high")
      .flag("quiet", "no summary and no progress bar");
  return p;
}

Result<Heightfield> load_relief(const std::string& path, const ParsedArgs& a) {
  std::error_code ec;
  if (std::filesystem::exists(heightmap_sidecar_path(path), ec)) return load_heightmap(path);
  DepthImageOptions o;
  auto depth = a.number("depth-mm", o.depth_mm);
  auto pitch = a.number("pitch-mm", o.pitch_mm);
  if (!depth) return std::unexpected(depth.error());
  if (!pitch) return std::unexpected(pitch.error());
  o.depth_mm = *depth, o.pitch_mm = *pitch, o.invert = a.flags.count("invert") > 0;
  return load_depth_image(path, o);
}

bool is_svg(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".svg";
}

// An SVG outline: its closed paths become the outline of every vcarve operation without one, and
// the "relief" is a flat field over the outline's bounding box at --pitch-mm (stock top, no mask).
Result<Heightfield> svg_outline_relief(const std::string& path, const ParsedArgs& a,
                                       cam::JobSpec& job) {
  auto text = read_whole_file(path, "SVG outline");
  if (!text) return std::unexpected(text.error());
  auto sub = cam::parse_svg_document(*text, path);
  if (!sub) return std::unexpected(sub.error());
  auto outline = cam::outline_of_subpaths(*sub, path);
  if (!outline) return std::unexpected(outline.error());
  if (auto ok = cam::check_outline(*outline); !ok) {
    Error e = ok.error();
    e.file = path;
    return std::unexpected(std::move(e));
  }
  bool any = false;
  for (auto& op : job.operations)
    if (op.strategy == cam::Strategy::vcarve)
      any = true, op.outline = op.outline.value_or(*outline);
  if (!any)
    return bad_option("strategy",
                      "an SVG outline is for --strategy vcarve (or vcarve operations in --spec)");
  auto pitch = a.number("pitch-mm", 0.1);
  if (!pitch) return std::unexpected(pitch.error());
  if (!(*pitch > 0)) return bad_option("pitch-mm", "must be > 0");
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  for (const auto& loop : outline->loops)
    for (const auto& p : loop)
      lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x), lo_y = std::min(lo_y, p.y),
      hi_y = std::max(hi_y, p.y);
  const int cols = static_cast<int>(std::ceil((hi_x - lo_x) / *pitch)) + 1;
  const int rows = static_cast<int>(std::ceil((hi_y - lo_y) / *pitch)) + 1;
  return Heightfield(rows, cols, *pitch, 0.0f);
}

// The single-operation spec the flags describe, as JSON text for parse_job_spec.
Result<std::string> spec_from_flags(const ParsedArgs& a) {
  nlohmann::json op = {{"strategy", a.get("strategy").value_or("raster-x")},
                       {"tool", a.get("tool").value_or("ball3.175")}};
  const std::pair<const char*, const char*> numbers[] = {{"stepover-mm", "stepover_mm"},
                                                         {"scallop-mm", "scallop_mm"},
                                                         {"stepdown-mm", "stepdown_mm"},
                                                         {"stock-to-leave-mm", "stock_to_leave_mm"},
                                                         {"corner-split-rad", "corner_split_rad"}};
  for (auto [flag, key] : numbers)
    if (a.has(flag)) {
      auto v = a.number(flag, 0);
      if (!v) return std::unexpected(v.error());
      op[key] = *v;
    }
  if (a.has("max-depth-mm")) {
    auto v = a.number("max-depth-mm", 0);
    if (!v) return std::unexpected(v.error());
    op["max_depth_mm"] = *v;
  }
  if (auto t = a.get("clearing-tool")) op["clearing_tool"] = *t;
  if (auto m = a.get("vcarve-method")) op["method"] = *m;
  if (auto c = a.get("cut")) op["cut"] = *c;
  if (auto b = a.get("boundary")) op["boundary"] = *b;
  nlohmann::json spec = {{"operations", nlohmann::json::array({op})}};
  if (auto d = a.get("dialect")) spec["dialect"] = *d;
  for (auto [flag, key] :
       {std::pair{"tolerance-mm", "tolerance_mm"}, std::pair{"safe-z-mm", "safe_z_mm"}})
    if (a.has(flag)) {
      auto v = a.number(flag, 0);
      if (!v) return std::unexpected(v.error());
      spec[key] = *v;
    }
  if (a.has("stock-thickness-mm")) {
    auto v = a.number("stock-thickness-mm", 0);
    if (!v) return std::unexpected(v.error());
    spec["stock"] = {{"thickness_mm", *v}};
  }
  nlohmann::json origin = nlohmann::json::object();
  if (auto o = a.get("origin")) {
    if (*o != "lower-left" && *o != "center")
      return bad_option("origin", "must be lower-left or center");
    origin["xy"] = *o == "center" ? "center" : "lower_left";
  }
  if (auto z = a.get("z-zero")) {
    if (*z != "stock-top" && *z != "table")
      return bad_option("z-zero", "must be stock-top or table");
    origin["z"] = *z == "table" ? "table" : "stock_top";
  }
  if (!origin.empty()) spec["origin"] = origin;
  if (a.flags.count("comments")) spec["comments"] = true;
  return spec.dump();
}

// The job for --spec: a plain toolpath spec (docs/job-spec.md) or the daemon's job document, whose
// daemon-only keys (machine, name, dry_run, input_kind, bas_relief, mesh_relief) are checked as
// bassod checks them and set aside with a note on stderr. Read once, every problem reported.
Result<cam::JobSpec> job_from_document(std::string_view text, const std::string& path,
                                       const cam::ToolLibrary& library, bool quiet) {
  auto doc = pipeline::parse_job_document(text, {.tools = &library, .source = path});
  if (!doc) return std::unexpected(doc.error());
  if (doc->input_kind == pipeline::InputKind::gcode) {
    Error e{ErrorCode::invalid_spec,
            "is gcode: that job streams a ready program; there is no toolpath to plan"
            " (a key of the daemon's job document, docs/api.md)"};
    e.file = path;
    e.field = "input_kind";
    return std::unexpected(e);
  }
  if (!quiet && !doc->present_daemon_keys.empty()) {
    std::string list;
    for (const auto& k : doc->present_daemon_keys) list += (list.empty() ? "" : ", ") + k;
    std::fprintf(stderr,
                 "basso toolpath: note: %s is a bassod job document; using its toolpath spec and "
                 "setting aside %s "
                 "(docs/job-spec.md)\n",
                 path.c_str(), list.c_str());
  }
  std::optional<cam::JobSpec>& toolpath = doc->toolpath;
  if (!toolpath)  // parse_job_document gives every picture or model job one
    return fail(ErrorCode::internal, "the job document has no toolpath part");
  return std::move(*toolpath);
}

std::string clock_text(double seconds) {
  const long s = std::lround(seconds);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  return buf;
}

// A one-line progress bar on stderr, redrawn in place; only on a terminal.
struct ProgressBar {
  bool on = false;
  int last = -1;
  void operator()(double f, std::string_view operation) {
    if (!on) return;
    const int pct = static_cast<int>(std::floor(f * 100));
    if (pct == last) return;
    last = pct;
    const int width = 30, fill = pct * width / 100;
    std::fprintf(stderr, "\r[%s%s] %3d%% %s   ", std::string(fill, '#').c_str(),
                 std::string(width - fill, ' ').c_str(), pct, std::string(operation).c_str());
    if (pct >= 100) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
};

Result<void> run(const ParsedArgs& a) {
  const std::string input = a.positional.front();
  const auto output = a.get("output");
  if (!output) return bad_option("output", "give the G-code file with -o OUT.nc");
  const bool quiet = a.flags.count("quiet") > 0;

  auto library = cam::load_tool_library(a.get("tools").value_or(cam::default_tool_library_path()));
  if (!library) {
    Error e = library.error();
    if (e.code == ErrorCode::file_not_found && !a.has("tools"))
      e.message += " (give --tools FILE or set BASSO_TOOLS; basso ships config/tools.json)";
    return std::unexpected(std::move(e));
  }

  Result<cam::JobSpec> job = fail(ErrorCode::internal, "no job");
  if (auto spec_path = a.get("spec")) {
    for (const char* single :
         {"tool", "strategy", "stepover-mm", "scallop-mm", "stepdown-mm", "stock-to-leave-mm",
          "cut", "boundary", "tolerance-mm", "safe-z-mm", "origin", "z-zero", "stock-thickness-mm",
          "max-depth-mm", "clearing-tool", "vcarve-method", "corner-split-rad"})
      if (a.has(single))
        return bad_option(single, "is for jobs without --spec; put it in the spec instead");
    auto text = read_whole_file(*spec_path, "job spec");
    if (!text) return std::unexpected(text.error());
    job = job_from_document(*text, *spec_path, *library, quiet);
  } else {
    auto text = spec_from_flags(a);
    if (!text) return std::unexpected(text.error());
    job = cam::parse_job_spec(*text, *library, "command line");
  }
  if (!job) return std::unexpected(job.error());
  if (auto d = a.get("dialect"); d && a.has("spec")) {
    auto dialect = cam::dialect_from_string(*d);
    if (!dialect) return bad_option("dialect", dialect.error().message);
    job->dialect = *dialect;
  }

  auto relief = is_svg(input) ? svg_outline_relief(input, a, *job) : load_relief(input, a);
  if (!relief) return std::unexpected(relief.error());

  const auto t0 = std::chrono::steady_clock::now();
  ProgressBar bar{.on = !quiet && ::isatty(STDERR_FILENO) != 0};
  pipeline::StageControl control;
  control.progress = [&](double f, std::string_view operation) { bar(f, operation); };
  auto planned = pipeline::toolpath_stage(*relief, *job, control);
  if (!planned) return std::unexpected(planned.error());
  const cam::Toolpath* toolpath = &planned->toolpath;
  const std::string* gcode = &planned->gcode;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::error_code ec;
  if (const auto dir = std::filesystem::path(*output).parent_path(); !dir.empty())
    std::filesystem::create_directories(dir, ec);
  std::ofstream out(*output, std::ios::binary);
  if (!out || !out.write(gcode->data(), static_cast<std::streamsize>(gcode->size())) ||
      !out.flush())
    return fail(ErrorCode::io_error, "cannot write the G-code", *output);

  if (quiet) return {};
  const auto sum = cam::summarize(*toolpath);
  std::size_t lines = 0;
  for (char c : *gcode) lines += c == '\n';
  std::printf(
      "%s: %zu operation%s, %zu moves, cutting %.1f mm, rapid %.1f mm, %zu retracts, "
      "feed time %s (%.0f s), G-code %zu bytes, %zu lines (%s) in %.2f s\n",
      output->c_str(), sum.operations, sum.operations == 1 ? "" : "s", sum.moves,
      sum.cutting_length_mm, sum.rapid_length_mm, sum.retracts, clock_text(sum.feed_time_s).c_str(),
      sum.feed_time_s, gcode->size(), lines, std::string(cam::to_string(job->dialect)).c_str(),
      seconds);
  for (std::size_t i = 0; i < toolpath->operations.size(); ++i) {
    cam::Toolpath one;
    one.operations.push_back(toolpath->operations[i]);
    const auto s = cam::summarize(one);
    std::printf("  %zu. %s (T%d %s): %zu moves, cutting %.1f mm, feed time %s\n", i + 1,
                one.operations[0].name.c_str(), one.operations[0].tool_number,
                one.operations[0].tool.name.c_str(), s.moves, s.cutting_length_mm,
                clock_text(s.feed_time_s).c_str());
  }
  return {};
}

}  // namespace

int run_toolpath(std::span<const std::string> args) {
  auto parsed = toolpath_parser().parse_or_help(args, kName);
  if (!parsed) return parsed.error();
  if (auto done = run(*parsed); !done) return report_error(kName, done.error());
  return 0;
}

}  // namespace basso::cli
