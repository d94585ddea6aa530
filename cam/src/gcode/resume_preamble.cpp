#include "basso/cam/gcode/resume_preamble.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "gcode/gcode_block.h"
#include "resume_frames.h"
#include "resume_skipped.h"

// The preamble is built by executing each of its blocks on a second interpreter while its frames
// (resume_frames.h) are followed, so every choice sees exactly the state the controller will have.

namespace basso::cam {
namespace {

using detail::Anchor;
using detail::block_of;
using detail::Frames;
using Skipped = detail::SkippedLines;

constexpr const char* kAxis[3] = {"X", "Y", "Z"};

// Up to 6 decimals, trailing zeros dropped ("10", "-1.5", "0.000125").
std::string num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6f", std::abs(v) < 5e-7 ? 0.0 : v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  return s;
}

double axis(const Point3& p, std::size_t a) { return a == 0 ? p.x : a == 1 ? p.y : p.z; }

Error refuse(int from_line, const std::string& why, int line = 0) {
  Error e{ErrorCode::unsupported,
          "cannot resume at line " + std::to_string(from_line) + ": " + why};
  e.line = line;
  return e;
}

std::string stored_offset_changed(std::size_t k, int line) {
  return "G" + std::to_string(54 + k) + "'s stored offset, which the G10 at line " +
         std::to_string(line) +
         " changes from a tool position or after the line (the first run may have stored the new "
         "value); basso cannot know the one the line needs";
}

// Why an axis anchored at `a` cannot be reached, for the operator.
std::string unreachable_why(const Anchor& a, std::size_t ax, int line) {
  const std::string what = std::string("the start point's ") + kAxis[ax];
  const std::string at = line ? " (line " + std::to_string(line) + ")" : "";
  if (a.uses(detail::start_position))
    return what + " depends on where the tool was before the program's first move" + at +
           ": no absolute move set it, or a G92 / G10 L20 counted from that unknown position";
  if (a.uses(detail::probe_contact))
    return what + " is where the G38 probe" + at + " stopped, which basso does not know";
  if (a.uses(detail::stored_g28) || a.uses(detail::stored_g30))
    return what + " is the controller's stored G28/G30 position" + at +
           ", which basso does not know";
  return what + at +
         " mixes machine coordinates and work offsets in a way the preamble cannot repeat";
}

// The refusal for an axis anchored at `a`; `line` moved it last.
Error unreachable(int from_line, const Anchor& a, std::size_t ax, int line,
                  const Skipped& program) {
  for (std::size_t k = 0; k < 6; ++k)
    if (a.uses(detail::operator_offset + static_cast<int>(k)) && program.changed_work[k][ax])
      return refuse(from_line,
                    std::string("the start point's ") + kAxis[ax] + " counts from " +
                        stored_offset_changed(k, program.changed_work[k][ax]),
                    program.changed_work[k][ax]);
  return refuse(from_line, unreachable_why(a, ax, line), line);
}

struct Builder {
  int from_line;
  const ResumeOptions& options;
  ReaderOptions reader;
  const Skipped& skipped;
  GcodeInterpreter interp;
  Frames frames;
  std::vector<std::string> lines;

  const ModalState& now() const { return interp.state(); }
  const ModalState& goal() const { return skipped.state; }
  bool grbl() const { return options.dialect == GcodeDialect::grbl; }

  Result<void> emit(std::string line) {
    const int n = static_cast<int>(lines.size()) + 1;
    auto r = interp.execute_line(line, n);
    if (!r)
      return fail(ErrorCode::internal,
                  "resume preamble block '" + line + "' does not execute: " + r.error().message);
    if (auto block = block_of(line, n, reader))
      detail::follow_line(frames, *block, interp.state(), n);
    lines.push_back(std::move(line));
    return {};
  }
  Anchor frame_anchor(int k, std::size_t a) const {
    const auto ks = static_cast<std::size_t>(k);
    return frames.work[ks][a] + frames.g92[a] + (a == 2 ? frames.tlo : Anchor{});
  }
  double frame_offset(int k, std::size_t a) const {
    const auto ks = static_cast<std::size_t>(k);
    return axis(now().work_offsets[ks], a) + axis(now().g92_offset, a) +
           (a == 2 ? now().tool_length_offset_mm : 0.0);
  }
  // A frame in which axis a reaches `target`: a coordinate system 0..5, or -1 for G53.
  std::optional<int> frame_for(std::size_t a, const Anchor& target) const {
    const int preferred = goal().coord_system;
    if (frame_anchor(preferred, a) == target) return preferred;
    if (target == Anchor{}) return -1;
    for (int k = 0; k < (grbl() ? 6 : 1); ++k)
      if (frame_anchor(k, a) == target) return k;
    return std::nullopt;
  }
  // "G54 G0 Z5" / "G53 G1 Z-1": a move of the listed axes to `to` (interpreter mm) in frame k.
  std::string move(int k, const char* g, std::initializer_list<std::size_t> axes,
                   const Point3& to) const {
    std::string s = k < 0 ? "G53 " : "G" + std::to_string(54 + k) + " ";
    s += g;
    for (std::size_t a : axes)
      s += std::string(" ") + kAxis[a] + num(axis(to, a) - (k < 0 ? 0.0 : frame_offset(k, a)));
    return s;
  }

  Result<void> build();
  Result<void> restore_offsets();
  Result<void> restore_modes();
  Result<void> check() const;
};

Result<void> Builder::build() {
  const ModalState& g = goal();
  const Frames& want = skipped.frames;
  if (want.home_line)
    return std::unexpected(refuse(from_line,
                                  "G28.1/G30.1 stores a home position the preamble cannot restore",
                                  want.home_line));
  if (g.motion == MotionMode::probe)
    return std::unexpected(refuse(from_line, "the line continues a modal G38 probe"));
  if (auto r = emit(grbl() ? "G21 G90 G91.1 G94 G17" : "G21 G90 G91.1 G94 G17 G40"); !r) return r;
  if (skipped.sets_g92)
    if (auto r = emit("G92.1"); !r) return r;
  if (skipped.sets_tlo)
    if (auto r = emit("G49"); !r) return r;
  for (int k = 0; k < 6;
       ++k) {  // offsets the program set from numbers (G10 L2, or L20 at a known point)
    std::string words;
    for (std::size_t a = 0; a < 3; ++a)
      if (want.work_line[static_cast<std::size_t>(k)][a] &&
          want.work[static_cast<std::size_t>(k)][a] == Anchor{})
        words +=
            std::string(" ") + kAxis[a] + num(axis(g.work_offsets[static_cast<std::size_t>(k)], a));
    if (!words.empty())
      if (auto r = emit("G10 L2 P" + std::to_string(k + 1) + words); !r) return r;
  }
  // Frames of the start point, per axis.
  std::array<int, 3> frame{};
  for (std::size_t a = 0; a < 3; ++a) {
    auto f = frame_for(a, want.position[a]);
    if (!f)
      return std::unexpected(
          unreachable(from_line, want.position[a], a, want.position_line[a], skipped));
    frame[a] = *f;
  }
  const Point3 start = g.position;
  const auto k = static_cast<std::size_t>(g.coord_system);
  const Anchor safe_anchor = want.work[k][2] + want.g92[2] + want.tlo;
  if (!(safe_anchor == want.position[2]))
    return std::unexpected(
        refuse(from_line,
               "the start point's Z (line " + std::to_string(want.position_line[2]) +
                   ") is not in the line's work coordinates, so basso cannot tell whether it "
                   "is above safe Z; resume from a line after the next work-coordinate Z move",
               want.position_line[2]));
  const double safe =
      options.safe_z_mm + axis(g.work_offsets[k], 2) + g.g92_offset.z + g.tool_length_offset_mm;
  Point3 above = start;
  above.z = std::max(safe, start.z);
  if (auto r = emit(move(frame[2], "G0", {2}, above)); !r) return r;  // retract first
  if (!grbl() && g.tool_changes > 0)
    if (auto r = emit("T" + std::to_string(g.tool_number) + " M6"); !r) return r;
  if (g.selected_tool != now().selected_tool)
    if (auto r = emit("T" + std::to_string(g.selected_tool)); !r) return r;
  if (g.spindle != SpindleState::off) {
    if (auto r = emit(std::string(g.spindle == SpindleState::cw ? "M3" : "M4") + " S" +
                      num(g.spindle_rpm));
        !r)
      return r;
    if (options.spindle_dwell_s > 0)
      if (auto r = emit("G4 P" + num(options.spindle_dwell_s)); !r) return r;
  } else {
    if (start.z < above.z && skipped.spindle_was_on)
      return std::unexpected(
          refuse(from_line, "the spindle is off at the line while the tool is below safe Z"));
    if (g.spindle_rpm != 0)
      if (auto r = emit("S" + num(g.spindle_rpm)); !r) return r;
  }
  if (frame[0] == frame[1]) {
    if (auto r = emit(move(frame[0], "G0", {0, 1}, above)); !r) return r;
  } else {
    for (std::size_t a : {0u, 1u})
      if (auto r = emit(move(frame[a], "G0", {a}, above)); !r) return r;
  }
  if (start.z < above.z) {
    const double plunge = skipped.plunge_feed.value_or(options.default_plunge_feed_mm_per_min);
    if (auto r = emit(move(frame[2], "G1", {2}, start) + " F" + num(plunge)); !r) return r;
  }
  if (auto r = restore_offsets(); !r) return r;
  return restore_modes();
}

// At the start point: offsets the program took from a tool position, then the coordinate system.
Result<void> Builder::restore_offsets() {
  const ModalState& g = goal();
  const Frames& want = skipped.frames;
  for (int k = 0; k < 6; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    std::string words;
    for (std::size_t a = 0; a < 3; ++a) {
      if (!want.work_line[ks][a] || want.work[ks][a] == Anchor{}) continue;
      const Anchor tlo = a == 2 ? frames.tlo : Anchor{};
      if (!(frames.position[a] - frames.g92[a] - tlo == want.work[ks][a]))
        return std::unexpected(refuse(from_line,
                                      "G10 L20 set G" + std::to_string(54 + k) + " " + kAxis[a] +
                                          " from a tool position the preamble cannot reproduce",
                                      want.work_line[ks][a]));
      const double v = axis(now().position, a) - axis(now().g92_offset, a) -
                       (a == 2 ? now().tool_length_offset_mm : 0.0) - axis(g.work_offsets[ks], a);
      words += std::string(" ") + kAxis[a] + num(v);
    }
    if (!words.empty())
      if (auto r = emit("G10 L20 P" + std::to_string(k + 1) + words); !r) return r;
  }
  if (auto r = emit("G" + std::to_string(54 + g.coord_system)); !r)
    return r;  // moves may have left another
  if (skipped.sets_g92) {
    const auto k = static_cast<std::size_t>(g.coord_system);
    std::string words;
    for (std::size_t a = 0; a < 3; ++a) {
      if (axis(g.g92_offset, a) == 0.0 && want.g92[a] == Anchor{}) continue;
      const Anchor tlo = a == 2 ? frames.tlo : Anchor{};
      if (!(frames.position[a] - frames.work[k][a] - tlo == want.g92[a]))
        return std::unexpected(
            refuse(from_line,
                   std::string("the G92 offset of ") + kAxis[a] +
                       " was taken at a tool position the preamble cannot reproduce",
                   want.g92_line));
      words += std::string(" ") + kAxis[a] +
               num(axis(now().position, a) - axis(now().work_offsets[k], a) -
                   (a == 2 ? now().tool_length_offset_mm : 0.0) - axis(g.g92_offset, a));
    }
    if (!words.empty())
      if (auto r = emit("G92" + words); !r) return r;
  }
  if (skipped.sets_tlo && g.tool_length_offset_mm != 0.0)
    if (auto r = emit("G43.1 Z" + num(g.tool_length_offset_mm)); !r) return r;
  return {};
}

// The line's modes, in one block.
Result<void> Builder::restore_modes() {
  const ModalState& g = goal();
  std::string w;
  auto add = [&](const std::string& word) { w += (w.empty() ? "" : " ") + word; };
  if (g.inches) add("G20");
  if (!g.absolute) add("G91");
  if (g.arc_center_absolute) add("G90.1");
  if (g.plane == Plane::xz) add("G18");
  if (g.plane == Plane::yz) add("G19");
  if (g.inverse_time)
    add("G93");
  else if (g.feed_set)
    add("F" + num(g.feed_mm_per_min / (g.inches ? 25.4 : 1.0)));
  if (g.coolant) add("M8");
  if (g.path_mode == PathMode::exact_stop) add("G61.1");
  if (g.path_mode == PathMode::blending) add("G64");
  if (g.motion != now().motion) {
    if (g.motion == MotionMode::rapid) add("G0");
    if (g.motion == MotionMode::feed) add("G1");
    if (g.motion == MotionMode::none) add("G80");
  }
  if (w.empty()) return {};
  return emit(w);
}

// The preamble's final state against the line's: numbers (the interpreter's) and frames.
Result<void> Builder::check() const {
  const ModalState& g = goal();
  const ModalState& p = now();
  const Frames& want = skipped.frames;
  auto near = [](const Point3& a, const Point3& b) {
    return std::abs(a.x - b.x) < 1e-5 && std::abs(a.y - b.y) < 1e-5 && std::abs(a.z - b.z) < 1e-5;
  };
  bool same = near(p.position, g.position) && near(p.g92_offset, g.g92_offset) &&
              std::abs(p.tool_length_offset_mm - g.tool_length_offset_mm) < 1e-5 &&
              p.inches == g.inches && p.absolute == g.absolute &&
              p.arc_center_absolute == g.arc_center_absolute && p.plane == g.plane &&
              p.inverse_time == g.inverse_time && p.spindle == g.spindle &&
              std::abs(p.spindle_rpm - g.spindle_rpm) < 1e-5 && p.coord_system == g.coord_system &&
              p.coolant == g.coolant && p.path_mode == g.path_mode &&
              p.selected_tool == g.selected_tool && p.tool_number == g.tool_number;
  for (std::size_t k = 0; k < 6; ++k) same = same && near(p.work_offsets[k], g.work_offsets[k]);
  if (!g.inverse_time && g.feed_set)
    same = same && std::abs(p.feed_mm_per_min - g.feed_mm_per_min) <
                       1e-4;  // 6 decimals in inches: 1.3e-5 mm/min
  if (g.motion != MotionMode::arc_cw && g.motion != MotionMode::arc_ccw)
    same = same && p.motion == g.motion;
  if (!same)
    return fail(ErrorCode::internal, "resume preamble does not reproduce the state at line " +
                                         std::to_string(from_line));
  for (std::size_t k = 0; k < 6; ++k)
    for (std::size_t a = 0; a < 3; ++a)
      if (!(frames.work[k][a] == want.work[k][a]))
        return std::unexpected(refuse(from_line,
                                      stored_offset_changed(k, skipped.changed_work[k][a]),
                                      skipped.changed_work[k][a]));
  if (!(frames.position == want.position && frames.g92 == want.g92 && frames.tlo == want.tlo))
    return std::unexpected(refuse(
        from_line, "the offsets before it mix coordinate frames the preamble cannot restore"));
  return {};
}

}  // namespace

Result<ResumePreamble> resume_preamble(std::string_view program, int from_line,
                                       const ResumeOptions& options) {
  if (!(options.safe_z_mm > 0) || !std::isfinite(options.safe_z_mm))
    return fail(ErrorCode::invalid_argument, "safe_z_mm must be a finite number > 0");
  if (!(options.spindle_dwell_s >= 0) || !std::isfinite(options.spindle_dwell_s))
    return fail(ErrorCode::invalid_argument, "spindle_dwell_s must be a finite number >= 0");
  if (!(options.default_plunge_feed_mm_per_min > 0) ||
      !std::isfinite(options.default_plunge_feed_mm_per_min))
    return fail(ErrorCode::invalid_argument,
                "default_plunge_feed_mm_per_min must be a finite number > 0");
  const auto lines = detail::split_lines(program);
  if (from_line < 1 || static_cast<std::size_t>(from_line) > lines.size())
    return fail(ErrorCode::invalid_argument, "from_line " + std::to_string(from_line) +
                                                 " is outside the program (1.." +
                                                 std::to_string(lines.size()) + ")");
  ResumePreamble out;
  if (from_line == 1) return out;
  ReaderOptions reader;
  reader.dialect = options.dialect;
  auto skipped = detail::run_skipped_lines(lines, from_line, reader);
  if (!skipped) return std::unexpected(skipped.error());
  const ModalState& g = skipped->state;
  if (g.motion == MotionMode::arc_cw || g.motion == MotionMode::arc_ccw) {
    auto line = block_of(lines[static_cast<std::size_t>(from_line - 1)], from_line, reader);
    if (!line || !line->motion)
      return std::unexpected(
          refuse(from_line,
                 "the line continues a modal G2/G3 arc; resume from the line that gives G2/G3"));
  }
  Builder b{from_line, options, reader, *skipped, GcodeInterpreter(reader), {}, {}};
  b.frames =
      detail::resume_start_frames(skipped->changed_work, skipped->sets_g92, skipped->sets_tlo);
  if (auto r = b.build(); !r) return std::unexpected(r.error());
  if (auto r = b.check(); !r) return std::unexpected(r.error());
  out.lines = std::move(b.lines);
  out.start = g.position;
  out.plunge_feed_mm_per_min =
      skipped->plunge_feed.value_or(options.default_plunge_feed_mm_per_min);
  return out;
}

}  // namespace basso::cam
