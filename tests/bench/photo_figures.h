#pragma once
// Shared by the toolpath benchmarks on photographs (toolpath.cpp, waterline_roughing.cpp): the
// photographs as depth maps and the figures every program gets (process CPU, lines, the exact
// swept gouge, and from its text read back: planned time on both machine profiles, lengths,
// retracts).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>

#include "basso/cam/cl/gouge_check.h"
#include "basso/cam/gcode/gcode_interpreter.h"
#include "basso/cam/simulate/machine_profile.h"
#include "basso/cam/simulate/run_time_planner.h"
#include "basso/cam/toolpath_summary.h"
#include "basso/core/heightmap_io.h"
#include "cam/toolpath_checks.h"

namespace basso::bench {

// LinuxCNC's image-to-gcode behind one script (make-relief, make-photo, run).
inline const std::string kPeerScript =
    std::string(BASSO_SOURCE_DIR) + "/tests/bench/image_to_gcode_peer.py";

// Three kinds from Debian's opencv-doc (scripts/deps.sh): baboon (fur and whiskers), building
// (straight edges, windows), fruits (smooth shaded curves).
inline constexpr const char* kPhotos[] = {"baboon", "building", "fruits"};
inline constexpr double kPhotoDepthMm = 5.0;

// Photograph i resized to 1000 x 1000 by the peer script's make-photo (once, to $TMPDIR).
inline std::string photo_png(int i) {
  static std::map<int, std::string> made;
  if (auto it = made.find(i); it != made.end()) return it->second;
  const std::string name = kPhotos[i];
  const auto p = std::filesystem::temp_directory_path() / ("basso_bench_photo_" + name + ".png");
  if (!std::filesystem::exists(p)) {
    const std::string src = "/usr/share/doc/opencv-doc/examples/data/" + name + ".jpg";
    const std::string cmd =
        "/usr/bin/python3 " + kPeerScript + " make-photo " + src + " " + p.string() + " 1000";
    if (std::system(cmd.c_str()) != 0)
      std::fprintf(stderr, "cannot make %s (opencv-doc?)\n", p.c_str());
  }
  return made[i] = p.string();
}

// Its depth map, 0.1 mm/px: white = the stock top, black = kPhotoDepthMm deep.
inline const Heightfield& photo(int i) {
  static std::map<int, Heightfield> fields;
  if (auto it = fields.find(i); it != fields.end()) return it->second;
  auto f = load_depth_image(photo_png(i), {.depth_mm = kPhotoDepthMm, .pitch_mm = 0.1});
  if (!f) {
    std::fprintf(stderr, "%s\n", f.error().to_string().c_str());
    std::exit(1);
  }
  return fields[i] = std::move(*f);
}

// CPU time of the whole process (all threads), s.
inline double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

inline std::size_t count_lines(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

// Deepest gouge (mm) of the program by the exact swept-envelope criterion the strategies and the
// dry run use (gouge_check.h), into the relief enlarged by `stock_to_leave_mm`, arcs as GRBL and
// the ideal arc cut them: 0 means no move cuts below any sample.
inline double max_gouge_mm(const cam::Toolpath& tp, const Heightfield& field,
                           double stock_to_leave_mm = 0.0) {
  double worst = 0.0;
  for (const auto& op : tp.operations) {
    const cam::GougeChecker checker(field, op.tool, {.stock_to_leave_mm = stock_to_leave_mm});
    for (std::size_t i = 1; i < op.moves.size(); ++i)
      for (const auto& [a, b] : cam::test::move_pieces(op.moves[i - 1].end, op.moves[i]))
        worst = std::max(worst, checker.gouge_mm(a, b));
  }
  return worst;
}

// Planned time (both machine profiles), lengths and retracts of a program, from its text; the
// counters' names start with `prefix`.
inline void program_counters(benchmark::State& state, const std::string& text,
                             const std::string& prefix = "") {
  auto tp = cam::read_gcode(text);
  if (!tp) return state.SkipWithError(tp.error().to_string().c_str());
  const auto sum = cam::summarize(*tp);
  state.counters[prefix + "cutting_mm"] = sum.cutting_length_mm;
  state.counters[prefix + "rapid_mm"] = sum.rapid_length_mm;
  state.counters[prefix + "retracts"] = static_cast<double>(sum.retracts);
  for (const char* machine : {"grbl-defaults", "hobby-router"}) {
    auto profile = cam::load_machine_profile(std::string(BASSO_SOURCE_DIR) + "/config/machines/" +
                                             machine + ".json");
    if (!profile) return state.SkipWithError(profile.error().to_string().c_str());
    if (auto t = cam::estimate_run_time(*tp, *profile))
      state.counters[prefix + "planned_s_" + machine] = t->planned_s;
  }
}

}  // namespace basso::bench
