#include "basso/cam/gcode/gcode_writer.h"

#include <charconv>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>

namespace basso::cam {

namespace {

constexpr std::size_t kGrblMaxLine = 79;  // characters before '\n'

class Writer {
 public:
  Writer(const GcodeOptions& o)
      : o_(o), unit_(o.dialect == GcodeDialect::grbl ? 1000.0 : 10000.0) {}

  // Fixed-point value in units of 10^-4 (scale_), at the resolution `unit` (1 / mm); Z rounds up
  // (never deeper than asked). `linear`: a G0/G1 axis word, at 3 decimals (1 um) in both dialects
  // — the shortest numbers at a resolution below any router's — or 4 (0.1 um) for a `fine` move;
  // everything else at the dialect's decimals (GRBL 3, LinuxCNC 4: it checks an arc's radii to
  // 0.1 % of the radius).
  long long fixed(double v, bool up, bool linear = false, bool fine = false) const {
    const double unit = linear ? (fine ? 10000.0 : 1000.0) : unit_;
    const double s = v * unit;
    const auto q = static_cast<long long>(up ? std::ceil(s - 1e-6) : std::llround(s));
    return q * static_cast<long long>(scale_ / unit);
  }
  // Appends q (units of 10^-decimals) in its shortest form: no trailing fraction zeros, no '.'
  // for whole numbers ("-1.25", "3").
  void append_number(std::string& out, long long q) const {
    if (q < 0) out += '-', q = -q;
    const auto unit = static_cast<long long>(scale_);
    const long long whole = q / unit;
    long long frac = q % unit;
    char buf[24];
    out.append(buf, std::to_chars(buf, buf + sizeof buf, whole).ptr);
    if (frac == 0) return;
    int digits = decimals_;
    while (frac % 10 == 0) frac /= 10, --digits;  // drop trailing zeros
    out += '.';
    char* end = std::to_chars(buf, buf + sizeof buf, frac).ptr;
    out.append(static_cast<std::size_t>(digits - (end - buf)), '0');  // leading zeros
    out.append(buf, end);
  }
  std::string number(long long q) const {
    std::string out;
    append_number(out, q);
    return out;
  }
  std::string plain(double v) const { return number(fixed(v, false)); }

  void line(std::string_view text) { line(text, {}); }
  // One line `head` + `body` (GRBL: cut at its line limit).
  void line(std::string_view head, std::string_view body) {
    const std::size_t at = out_.size();
    out_ += head;
    out_ += body;
    if (o_.dialect == GcodeDialect::grbl && out_.size() - at > kGrblMaxLine)
      out_.resize(at + kGrblMaxLine);
    out_ += '\n';
  }
  void comment(std::string text) {
    for (char& c : text)
      if (c == '(' || c == ')' || c == '\n' || c == '\r') c = ' ';
    line("(" + text.substr(0, kGrblMaxLine - 2) + ")");
  }

  Result<void> move(const Move& m);
  void motion(std::string_view g, const Point3& p, std::optional<double> feed, bool fine = false);
  void set_plane(Plane p);
  std::string take() { return std::move(out_); }
  void forget_motion() { last_g_.clear(); }

 private:
  const GcodeOptions& o_;
  static constexpr int decimals_ = 4;    // of the fixed-point values (trailing zeros dropped)
  static constexpr double scale_ = 1e4;  // fixed-point units per mm
  double unit_;                          // the dialect's resolution, 1 / mm
  std::string out_;
  std::string last_g_;  // modal motion word in effect ("G0", "G1", ...)
  std::string words_;   // scratch: the words of the line being written, each after a space
  // The motion line: its words (words_), led by g when g is not the modal word in effect.
  void motion_line(std::string_view g);
  long long last_f_ = -1;
  long long pos_[3] = {0, 0, 0};
  bool have_ = false;  // pos_ known
  Plane plane_ = Plane::xy;
};

void Writer::motion_line(std::string_view g) {
  if (g != last_g_) {
    last_g_ = g;
    line(g, words_);
  } else {
    line(std::string_view(words_).substr(1));
  }
}

void Writer::motion(std::string_view g, const Point3& p, std::optional<double> feed, bool fine) {
  const long long q[3] = {fixed(p.x, false, true, fine), fixed(p.y, false, true, fine),
                          fixed(p.z, true, true, fine)};
  words_.clear();
  const bool first_rapid = !have_ && g == "G0";
  if (first_rapid) {  // unknown start: climb (or descend) in Z alone, then move over
    words_ = " Z";
    append_number(words_, q[2]);
    line("G0", words_);
    words_.clear();
    last_g_ = "G0";
    pos_[2] = q[2];
  }
  static constexpr char kAxis[3] = {'X', 'Y', 'Z'};
  for (int a = 0; a < 3; ++a) {
    if ((have_ && q[a] == pos_[a]) || (first_rapid && a == 2)) continue;
    words_ += ' ';
    words_ += kAxis[a];
    append_number(words_, q[a]);
  }
  if (feed) {
    const long long f = std::llround(*feed * 10.0);  // 0.1 mm/min resolution
    if (f != last_f_) {
      words_ += " F";
      append_number(words_, f * static_cast<long long>(scale_) / 10);
      last_f_ = f;
    }
  }
  for (int a = 0; a < 3; ++a) pos_[a] = q[a];
  have_ = true;
  if (words_.empty()) return;  // no motion: nothing to say
  motion_line(g);
}

void Writer::set_plane(Plane p) {
  if (p == plane_) return;
  plane_ = p;
  line(p == Plane::xy ? "G17" : p == Plane::xz ? "G18" : "G19");
}

Result<void> Writer::move(const Move& m) {
  const Point3& e = m.end;
  constexpr double kLimitMm = 1e6;  // 1 km: beyond any machine, and far inside fixed-point range
  const auto sane = [](double v) { return std::isfinite(v) && std::abs(v) < kLimitMm; };
  if (!sane(e.x) || !sane(e.y) || !sane(e.z) || !sane(m.center.x) || !sane(m.center.y) ||
      !sane(m.center.z) || !(std::abs(m.feed_mm_per_min) < kLimitMm) ||
      !(std::abs(m.dwell_s) < kLimitMm))
    return fail(ErrorCode::invalid_argument,
                "toolpath move with a non-finite or out-of-range coordinate, feed or dwell");
  switch (m.kind) {
    case MoveKind::rapid:
      motion("G0", e, std::nullopt, m.fine);
      return {};
    case MoveKind::feed:
      if (!(m.feed_mm_per_min > 0) || !std::isfinite(m.feed_mm_per_min))
        return fail(ErrorCode::invalid_argument, "feed move without a positive feed rate");
      motion("G1", e, m.feed_mm_per_min, m.fine);
      return {};
    case MoveKind::arc_cw:
    case MoveKind::arc_ccw: {
      if (!(m.feed_mm_per_min > 0))
        return fail(ErrorCode::invalid_argument, "arc without a feed rate");
      if (!have_) return fail(ErrorCode::invalid_argument, "arc from an unknown position");
      if (m.turns != 1 && o_.dialect == GcodeDialect::grbl)
        return fail(ErrorCode::unsupported, "GRBL has no multi-turn arcs (G2/G3 P)");
      set_plane(m.plane);
      const double start[3] = {pos_[0] / scale_, pos_[1] / scale_, pos_[2] / scale_};
      const double c[3] = {m.center.x, m.center.y, m.center.z};
      have_ = true;
      // Arcs always state their offsets; the axes follow the modal rule.
      const long long q[3] = {fixed(e.x, false), fixed(e.y, false), fixed(e.z, true)};
      words_.clear();
      static constexpr char kAxis[3] = {'X', 'Y', 'Z'};
      for (int a = 0; a < 3; ++a)
        if (q[a] != pos_[a]) words_ += ' ', words_ += kAxis[a], append_number(words_, q[a]);
      const char* names = "IJK";
      for (int a = 0; a < 3; ++a) {
        const bool in_plane = m.plane == Plane::xy   ? a != 2
                              : m.plane == Plane::xz ? a != 1
                                                     : a != 0;
        if (in_plane)
          words_ += ' ', words_ += names[a], append_number(words_, fixed(c[a] - start[a], false));
      }
      if (m.turns != 1) words_ += " P" + std::to_string(m.turns);
      const long long f = std::llround(m.feed_mm_per_min * 10.0);
      if (f != last_f_) {
        words_ += " F";
        append_number(words_, f * static_cast<long long>(scale_) / 10);
        last_f_ = f;
      }
      for (int a = 0; a < 3; ++a) pos_[a] = q[a];
      motion_line(m.kind == MoveKind::arc_cw ? "G2" : "G3");
      return {};
    }
    case MoveKind::dwell:
      line("G4 P" + plain(std::max(0.0, m.dwell_s)));
      return {};
    case MoveKind::pause:
      line("M0");
      return {};
    case MoveKind::home:
      line("G28");
      last_g_.clear();
      for (int a = 0; a < 3; ++a)
        pos_[a] = a == 0 ? fixed(e.x, false) : a == 1 ? fixed(e.y, false) : fixed(e.z, true);
      have_ = true;
      return {};
  }
  return {};
}

bool multi_tool(const Toolpath& tp) {
  for (const auto& op : tp.operations)
    if (op.tool_number != tp.operations.front().tool_number ||
        !(op.tool == tp.operations.front().tool))
      return true;
  return false;
}

}  // namespace

Result<std::string> write_gcode(const Toolpath& tp, const GcodeOptions& o) {
  if (o.dialect == GcodeDialect::linuxcnc && !(o.blend_tolerance_mm > 0))
    return fail(ErrorCode::invalid_argument, "blend_tolerance_mm must be > 0");
  if (!(o.spindle_dwell_s >= 0))
    return fail(ErrorCode::invalid_argument, "spindle_dwell_s must be >= 0");
  Writer w(o);
  const bool lcnc = o.dialect == GcodeDialect::linuxcnc;
  w.line(lcnc ? "G21 G90 G17 G94 G64 P" + w.plain(o.blend_tolerance_mm) : "G21 G90 G17 G94");
  const bool change_tools = multi_tool(tp);
  double rpm = 0;
  bool spindle_cw = true;
  const Tool* current = nullptr;
  for (std::size_t i = 0; i < tp.operations.size(); ++i) {
    const auto& op = tp.operations[i];
    if (o.comments) w.comment(op.name + ": " + op.tool.name);
    const bool new_tool = current && (!(op.tool == *current));
    if (change_tools && (new_tool || (lcnc && !current))) {  // LinuxCNC also loads the first tool
      if (rpm > 0) w.line("M5"), rpm = 0;
      if (lcnc) {
        w.line("T" + std::to_string(op.tool_number) + " M6");
      } else {
        w.comment("tool change: T" + std::to_string(op.tool_number) + " " + op.tool.name);
        w.line("M0");
      }
      w.forget_motion();
    }
    current = &op.tool;
    if (op.spindle_rpm > 0 && (op.spindle_rpm != rpm || op.spindle_clockwise != spindle_cw)) {
      w.line(std::string(op.spindle_clockwise ? "M3" : "M4") + " S" +
             std::to_string(std::llround(op.spindle_rpm)));
      if (o.spindle_dwell_s > 0) w.line("G4 P" + w.plain(o.spindle_dwell_s));
      rpm = op.spindle_rpm, spindle_cw = op.spindle_clockwise;
    } else if (op.spindle_rpm <= 0 && rpm > 0) {
      w.line("M5"), rpm = 0;
    }
    for (const auto& m : op.moves)
      if (auto ok = w.move(m); !ok) return std::unexpected(ok.error());
  }
  w.line("M5");
  w.line("M30");
  return w.take();
}

}  // namespace basso::cam
