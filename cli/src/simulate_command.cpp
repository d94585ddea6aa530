// `basso simulate PROGRAM.nc --stock-mm 100x100x20 --tool ball3 [--target relief.png]
//  [--machine config/machines/x.json] [--preview carved.png] [--error-map err.png]
//  [--report report.json]`: reads the G-code (line-accurate errors, exit 2), carves the stock in a
// dry run, estimates the run time and prints a summary with warnings and their line numbers.
// Multi-tool programs name a library tool per T number: `--tool T1=flat6 --tool T2=ball3` (or
// `--tool T1=flat6,T2=ball3`); each operation the reader splits off at a tool change (T<n> M6, or
// basso's GRBL "(tool change: T<n> ...)" + M0) carves with its own tool (docs/simulation.md).
// --grbl-check lists every line GRBL 1.1 would reject (exit 2 when there is one).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "args.h"
#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/gcode/grbl_check.h"
#include "basso/cam/simulate/dry_run.h"
#include "basso/cam/simulate/dry_run_output.h"
#include "basso/cam/simulate/machine_profile.h"
#include "basso/cam/tool_library.h"
#include "basso/core/heightmap_io.h"
#include "basso/core/image_io.h"

namespace basso::cli {
namespace {

constexpr const char* kName = "simulate";

ArgParser simulate_parser() {
  ArgParser p("basso simulate PROGRAM.nc --stock-mm WxHxT --tool NAME [options]",
              "Dry-runs a G-code program: reads it (errors name line and column), carves a stock\n"
              "Z-map with the tool along every move, estimates the machine time with a GRBL-like\n"
              "planner and compares the result with a target relief when one is given.");
  p.positionals(1, 1)
      .option("stock-mm", "WxHxT", "stock width x depth x thickness in mm (default 100x100x20)")
      .option("stock-origin-mm", "X,Y",
              "program X,Y of the stock's lower-left corner (default 0,0)")
      .option("pitch-mm", "P", "Z-map sample spacing (default 0.1, or the target's)")
      .option(
          "tool", "NAME|Tn=NAME",
          "tool from the library (e.g. ball3); for a multi-tool program one per\n"
          "                              T number, repeated or comma-separated: T1=flat6,T2=ball3")
      .option("tools", "TOOLS.json", "tool library (default: $BASSO_TOOLS, ./config/tools.json)")
      .option("tool-kind", "K", "inline tool: flat, ball, bull, vbit or tapered_ball")
      .option("tool-diameter-mm", "D", "inline tool: diameter")
      .option("target", "RELIEF.png",
              "relief heightmap to compare with (sidecar .json, or a depth picture)")
      .option("target-depth-mm", "D", "target picture without sidecar: relief depth (default 5)")
      .option("tolerance-mm", "T", "on-target band for the comparison (default 0.05)")
      .option("plunge-limit-mm", "D", "warn about feed plunges deeper than this (default 1)")
      .option("machine", "MACHINE.json",
              "machine profile for time and travel (default GRBL defaults)")
      .option("work-origin-mm", "X,Y,Z",
              "machine position of program zero (default: front-left, stock on the table)")
      .option("dialect", "D", "reader rules: linuxcnc (default; rs274 is the same) or grbl")
      .option("preview", "PNG", "write a shaded picture of the carved stock")
      .option("error-map", "PNG", "write the carved-vs-target error map (needs --target)")
      .option("report", "JSON", "write the report as JSON")
      .flag("grbl-check", "only list the lines GRBL 1.1 would reject, with its error numbers")
      .flag("quiet", "no summary");
  return p;
}

Result<std::vector<double>> numbers(const ParsedArgs& a, const std::string& name, char sep,
                                    std::size_t n) {
  std::vector<double> out;
  std::stringstream s(a.value(name));
  std::string part;
  while (std::getline(s, part, sep)) {
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !std::isfinite(v))
      return bad_option(name, "'" + part + "' is not a number");
    out.push_back(v);
  }
  if (out.size() != n) return bad_option(name, "needs " + std::to_string(n) + " numbers");
  return out;
}

// Every value of a repeated --tool (ArgParser keeps the last): `--tool V` and `--tool=V`. Every
// other simulate option but the flags takes a value, which is skipped.
std::vector<std::string> tool_values(std::span<const std::string> args) {
  static const std::set<std::string> kFlags = {"--grbl-check", "--quiet", "--help"};
  std::vector<std::string> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& t = args[i];
    if (t == "--tool" && i + 1 < args.size())
      out.push_back(args[++i]);
    else if (t.starts_with("--tool="))
      out.push_back(t.substr(7));
    else if (t.starts_with("--") && t.find('=') == std::string::npos && !kFlags.count(t))
      ++i;
  }
  return out;
}

// The tools a run names: one for every operation not named by number (`--tool NAME`, or the
// inline --tool-kind/--tool-diameter-mm), and one per T number (`--tool T2=ball3`).
struct ToolTable {
  std::optional<cam::Tool> every;
  std::map<int, cam::Tool> by_number;
};

Result<cam::Tool> inline_tool(const ParsedArgs& a) {
  cam::Tool t;
  auto kind = cam::tool_kind_from_string(a.get("tool-kind").value_or("ball"));
  if (!kind) return bad_option("tool-kind", kind.error().message);
  t.kind = *kind;
  auto d = a.number("tool-diameter-mm", 3.0);
  if (!d) return std::unexpected(d.error());
  t.diameter_mm = *d;
  char name[48];
  std::snprintf(name, sizeof name, "%s%g", std::string(cam::to_string(t.kind)).c_str(), *d);
  t.name = name;
  if (t.kind == cam::ToolKind::bull) t.corner_radius_mm = t.diameter_mm / 4;
  if (t.kind == cam::ToolKind::tapered_ball)
    t.tip_diameter_mm = t.diameter_mm / 3, t.taper_half_angle_deg = 10;
  return cam::validate(t);
}

// "T2" or "t2" -> 2 (1..99, the job spec's range); nullopt for anything else.
std::optional<int> tool_number(std::string_view s) {
  if (s.size() < 2 || s.size() > 3 || (s[0] != 'T' && s[0] != 't')) return std::nullopt;
  int n = 0;
  for (char c : s.substr(1)) {
    if (c < '0' || c > '9') return std::nullopt;
    n = n * 10 + (c - '0');
  }
  return n >= 1 ? std::optional<int>(n) : std::nullopt;
}

Result<ToolTable> tool_table(const ParsedArgs& a, const std::vector<std::string>& values) {
  ToolTable table;
  if (a.has("tool-kind") || a.has("tool-diameter-mm")) {
    auto t = inline_tool(a);
    if (!t) return std::unexpected(t.error());
    table.every = *t;
  }
  if (values.empty()) {
    if (!table.every)
      return bad_option("tool", "give --tool NAME (or --tool-kind and --tool-diameter-mm)");
    return table;
  }
  auto library = cam::load_tool_library(a.get("tools").value_or(cam::default_tool_library_path()));
  if (!library) return std::unexpected(library.error());
  for (const std::string& value : values) {
    std::stringstream list(value);
    for (std::string entry; std::getline(list, entry, ',');) {
      const auto eq = entry.find('=');
      const std::string name = eq == std::string::npos ? entry : entry.substr(eq + 1);
      const cam::Tool* t = library->find(name);
      if (!t)
        return bad_option("tool",
                          "unknown tool '" + name + "' (library has " + library->names() + ")");
      if (eq == std::string::npos) {
        if (table.every)
          return bad_option("tool",
                            "one tool for the whole program at most ('" + name + "' is a second)");
        table.every = *t;
        continue;
      }
      const auto n = tool_number(std::string_view(entry).substr(0, eq));
      if (!n) return bad_option("tool", "'" + entry + "': expected T<number>=NAME, e.g. T2=ball3");
      if (!table.by_number.emplace(*n, *t).second)
        return bad_option("tool", "T" + std::to_string(*n) + " is named twice");
    }
  }
  return table;
}

// Gives every operation its tool from the table. A program that changes tools must name them
// by number: one bare --tool for several T numbers is an error (it would carve every operation
// with one bit), unless some are named and the bare one fills in the rest.
Result<void> assign_tools(cam::Toolpath& toolpath, const ToolTable& table) {
  std::set<int> used;
  for (const auto& op : toolpath.operations)
    if (!op.moves.empty()) used.insert(op.tool_number);
  std::string list;
  for (int n : used) list += (list.empty() ? "T" : ", T") + std::to_string(n);
  if (table.by_number.empty() && used.size() > 1)
    return bad_option("tool", "the program changes tools (" + list +
                                  "): name each one, e.g. --tool T" +
                                  std::to_string(*used.begin()) + "=flat6 --tool T" +
                                  std::to_string(*used.rbegin()) + "=ball3");
  for (auto& op : toolpath.operations) {
    auto it = table.by_number.find(op.tool_number);
    if (it != table.by_number.end())
      op.tool = it->second;
    else if (table.every)
      op.tool = *table.every;
    else if (!op.moves.empty())
      return bad_option("tool", "no tool for T" + std::to_string(op.tool_number) +
                                    " (the program uses " + list + "): add --tool T" +
                                    std::to_string(op.tool_number) + "=NAME");
  }
  for (const auto& [n, tool] : table.by_number)
    if (!used.count(n))
      std::fprintf(stderr,
                   "basso simulate: note: T%d (%s) is not used by the program (it uses %s)\n", n,
                   tool.name.c_str(), list.empty() ? "no tool" : list.c_str());
  return {};
}

// "ball3" for one tool, "T1=flat6, T2=ball3" for several.
std::string tools_used(const cam::DryRunReport& r) {
  std::map<int, std::string> by_number;
  for (const auto& op : r.operations)
    if (op.moves > 0) by_number.emplace(op.tool_number, op.tool);
  std::set<std::string> names;
  for (const auto& [n, name] : by_number) names.insert(name);
  if (names.size() <= 1) return "tool " + (names.empty() ? std::string("none") : *names.begin());
  std::string out = "tools ";
  for (const auto& [n, name] : by_number)
    out += (out.size() > 6 ? ", T" : "T") + std::to_string(n) + "=" + name;
  return out;
}

Result<Heightfield> load_target(const ParsedArgs& a) {
  const std::string path = a.value("target");
  std::error_code ec;
  if (std::filesystem::exists(heightmap_sidecar_path(path), ec)) return load_heightmap(path);
  DepthImageOptions o;
  auto depth = a.number("target-depth-mm", 5.0);
  if (!depth) return std::unexpected(depth.error());
  o.depth_mm = *depth;
  auto pitch = a.number("pitch-mm", 0.1);
  if (!pitch) return std::unexpected(pitch.error());
  o.pitch_mm = *pitch;
  return load_depth_image(path, o);
}

// Options from the flags; the machine travel box from the profile and the work origin.
Result<cam::DryRunOptions> dry_run_options(const ParsedArgs& a, bool has_target) {
  cam::DryRunOptions o;
  if (a.has("stock-mm")) {
    auto v = numbers(a, "stock-mm", 'x', 3);
    if (!v) return std::unexpected(v.error());
    o.stock.size_x_mm = (*v)[0], o.stock.size_y_mm = (*v)[1], o.stock.thickness_mm = (*v)[2];
    o.use_target_grid = !a.has("pitch-mm");
  }
  if (a.has("stock-origin-mm")) {
    auto v = numbers(a, "stock-origin-mm", ',', 2);
    if (!v) return std::unexpected(v.error());
    o.stock.origin_x_mm = (*v)[0], o.stock.origin_y_mm = (*v)[1];
  }
  auto pitch = a.number("pitch-mm", 0.1);
  auto tol = a.number("tolerance-mm", 0.05);
  auto plunge = a.number("plunge-limit-mm", 1.0);
  if (!pitch || !tol || !plunge)
    return std::unexpected(!pitch ? pitch.error() : !tol ? tol.error() : plunge.error());
  o.stock.pitch_mm = *pitch, o.tolerance_mm = *tol, o.plunge_limit_mm = *plunge;
  o.use_target_grid = has_target && o.use_target_grid;
  if (a.has("machine")) {
    auto m = cam::load_machine_profile(a.value("machine"));
    if (!m) return std::unexpected(m.error());
    o.machine = *m;
    cam::Point3 origin{-m->travel_mm[0], -m->travel_mm[1], -m->travel_mm[2] + o.stock.thickness_mm};
    if (a.has("work-origin-mm")) {
      auto v = numbers(a, "work-origin-mm", ',', 3);
      if (!v) return std::unexpected(v.error());
      origin = {(*v)[0], (*v)[1], (*v)[2]};
    }
    // GRBL machine space after homing is [-travel, 0] per axis; program = machine - origin.
    o.check_travel = true;
    o.travel_min_mm = {-m->travel_mm[0] - origin.x, -m->travel_mm[1] - origin.y,
                       -m->travel_mm[2] - origin.z};
    o.travel_max_mm = {-origin.x, -origin.y, -origin.z};
  }
  return o;
}

std::string clock_time(double s) {
  char buf[32];
  const long total = std::lround(s);
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", total / 3600, total / 60 % 60, total % 60);
  return buf;
}

void print_summary(const cam::DryRunReport& r) {
  std::printf("moves: %zu (%zu rapid, %zu feed, %zu arc)\n", r.moves, r.rapid_moves, r.feed_moves,
              r.arc_moves);
  std::printf("cutting length: %.1f mm, rapid length: %.1f mm\n", r.cutting_length_mm,
              r.rapid_length_mm);
  std::printf(
      "run time: %s planned (%.1f s, with acceleration and corner speeds), %s feed-only (%.1f s)\n",
      clock_time(r.time.planned_s).c_str(), r.time.planned_s,
      clock_time(r.time.feed_only_s).c_str(), r.time.feed_only_s);
  std::printf("removed volume: %.1f cm^3 on a %d x %d Z-map at %.3f mm\n",
              r.removed_volume_mm3 / 1000.0, r.stock.cols, r.stock.rows, r.stock.pitch_mm);
  if (r.target) {
    const auto& t = *r.target;
    std::printf(
        "vs target: max gouge %.3f mm at X%.2f Y%.2f; stock left mean %.3f, p95 %.3f, max %.3f mm; "
        "%.1f %% within +-%.3f mm\n",
        t.max_gouge_mm, t.max_gouge_at.x, t.max_gouge_at.y, t.residual_mean_mm, t.residual_p95_mm,
        t.residual_max_mm, 100.0 * t.within_tolerance_share, t.tolerance_mm);
  }
  std::printf("warnings: %zu rapids into material, %zu deep plunges, %zu outside travel\n",
              r.rapid_into_material_count, r.deep_plunge_count, r.outside_travel_count);
  for (const auto& w : r.warnings)
    std::printf("  line %d: %s: %s\n", w.source_line, std::string(cam::to_string(w.kind)).c_str(),
                w.message.c_str());
}

int run_grbl_check(const std::string& path, bool quiet) {
  auto text = read_file_bytes(path, std::size_t{512} << 20);
  if (!text) return report_error(kName, text.error());
  const auto result = cam::check_grbl(*text, 1000);
  for (const auto& r : result.rejections)
    std::printf("%s:%d:%d: error:%d (%s): %s\n", path.c_str(), r.line, r.column, r.grbl_error,
                r.grbl_text.c_str(), r.message.c_str());
  if (!quiet) std::printf("%d lines, %zu GRBL would reject\n", result.lines, result.rejected);
  return result.rejected ? 2 : 0;
}

}  // namespace

int run_simulate(std::span<const std::string> args) {
  auto parsed = simulate_parser().parse_or_help(args, kName);
  if (!parsed) return parsed.error();
  const ParsedArgs& a = *parsed;
  const std::string program_path = a.positional[0];
  if (a.flags.count("grbl-check")) return run_grbl_check(program_path, a.flags.count("quiet") > 0);

  cam::ReaderOptions reader;
  if (auto d = a.get("dialect")) {
    // "rs274", the name this option had before the dialects were one, still reads as linuxcnc.
    auto dialect = cam::dialect_from_string(*d == "rs274" ? "linuxcnc" : *d);
    if (!dialect)
      return report_error(kName, bad_option("dialect", dialect.error().message).error());
    reader.dialect = *dialect;
  }
  auto toolpath = cam::read_gcode_file(program_path, reader);
  if (!toolpath) return report_error(kName, toolpath.error());
  auto tools = tool_table(a, tool_values(args));
  if (!tools) return report_error(kName, tools.error());
  if (auto ok = assign_tools(*toolpath, *tools); !ok) return report_error(kName, ok.error());
  std::optional<Heightfield> target;
  if (a.has("target")) {
    auto t = load_target(a);
    if (!t) return report_error(kName, t.error());
    target = std::move(*t);
  }
  if (a.has("error-map") && !target)
    return report_error(kName, bad_option("error-map", "needs --target").error());
  auto options = dry_run_options(a, target.has_value());
  if (!options) return report_error(kName, options.error());
  auto report = cam::dry_run(*toolpath, *options, target ? &*target : nullptr);
  if (!report) return report_error(kName, report.error());

  if (auto p = a.get("preview"))
    if (auto w = cam::write_carved_preview(report->stock, *p); !w)
      return report_error(kName, w.error());
  if (auto p = a.get("error-map"); p && target) {  // --error-map without --target: refused above
    auto img = cam::error_map_image(report->stock, *target, options->tolerance_mm);
    if (!img) return report_error(kName, img.error());
    if (auto w = cam::write_png(*img, *p); !w) return report_error(kName, w.error());
  }
  if (auto p = a.get("report")) {
    std::ofstream out(*p);
    out << cam::dry_run_report_json(*report);
    if (!out) return report_error(kName, Error{ErrorCode::io_error, "cannot write the report", *p});
  }
  if (!a.flags.count("quiet")) {
    std::printf("%s: %s, machine %s\n", program_path.c_str(), tools_used(*report).c_str(),
                options->machine.name.c_str());
    print_summary(*report);
  }
  return 0;
}

}  // namespace basso::cli
