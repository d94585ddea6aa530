// SVG path data → polylines (svg_path.h). Grammar: SVG 1.1 §8.3.9 (path data BNF); arcs:
// implementation notes F.6.5 (endpoint → centre parameterisation) and F.6.6 (radii correction).
#include "basso/cam/strategy/svg_path.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "basso/base/text_position.h"

namespace basso::cam {
namespace {

constexpr int kMaxChords = 100000;  // per arc or curve

class PathParser {
 public:
  PathParser(std::string_view d, const SvgPathOptions& o) : d_(d), o_(o) {}

  Result<std::vector<SvgSubpath>> run() {
    char cmd = 0;
    skip_separators();
    while (i_ < d_.size()) {
      const char c = d_[i_];
      if (std::isalpha(static_cast<unsigned char>(c))) {
        cmd = c;
        cmd_column_ = static_cast<int>(i_) + 1;
        ++i_;
        if (std::string_view("SsQqTt").find(c) != std::string_view::npos)
          return error(ErrorCode::unsupported, std::string("command '") + c +
                                                   "' (smooth/quadratic curves) is not supported; "
                                                   "use C, A or L");
        if (std::string_view("MmLlHhVvAaCcZz").find(c) == std::string_view::npos)
          return error(ErrorCode::parse_error, std::string("unknown command '") + c + "'");
      } else if (cmd == 0) {
        return error(ErrorCode::parse_error, "path data must start with M");
      } else if (cmd == 'Z' || cmd == 'z') {
        return error(ErrorCode::parse_error, "a number after Z");
      }
      if (out_.empty() && cmd != 'M' && cmd != 'm')
        return error(ErrorCode::parse_error, "path data must start with M");
      if (auto ok = command(cmd); !ok) return std::unexpected(ok.error());
      if (cmd == 'M') cmd = 'L';  // implicit repeats of moveto are linetos
      if (cmd == 'm') cmd = 'l';
      skip_separators();
    }
    return std::move(out_);
  }

 private:
  std::unexpected<Error> error(ErrorCode code, std::string message) const {
    Error e{code, std::move(message)};
    e.column = static_cast<int>(std::min(i_, d_.size())) + 1;
    return std::unexpected(e);
  }
  void skip_separators() {
    while (i_ < d_.size() && (std::isspace(static_cast<unsigned char>(d_[i_])) || d_[i_] == ','))
      ++i_;
  }
  Result<double> number(char cmd) {
    skip_separators();
    std::size_t j = i_;
    if (j < d_.size() && d_[j] == '+') ++j;  // from_chars takes no '+'
    double v = 0;
    const auto [end, ec] = std::from_chars(d_.data() + j, d_.data() + d_.size(), v);
    if (ec != std::errc() || !std::isfinite(v))
      return error(ErrorCode::parse_error, std::string("expected a number after '") + cmd + "'");
    i_ = static_cast<std::size_t>(end - d_.data());
    return v;
  }
  Result<bool> flag(char cmd) {
    skip_separators();
    if (i_ >= d_.size() || (d_[i_] != '0' && d_[i_] != '1'))
      return error(ErrorCode::parse_error,
                   std::string("expected an arc flag 0 or 1 after '") + cmd + "'");
    return d_[i_++] == '1';
  }
  void add(Point2 p) {
    out_.back().points.push_back({p.x, o_.flip_y ? -p.y : p.y});
    at_ = p;
  }
  Result<void> command(char cmd) {
    const bool rel = std::islower(static_cast<unsigned char>(cmd)) != 0;
    const char up = static_cast<char>(std::toupper(static_cast<unsigned char>(cmd)));
    const auto coord = [&](double v, double base) { return rel ? base + v : v; };
    if (up == 'Z') {
      if (!out_.empty()) {
        out_.back().closed = true;
        at_ = start_;
      }
      return {};
    }
    std::vector<double> v;
    const int count = up == 'H' || up == 'V' ? 1 : up == 'A' ? 7 : up == 'C' ? 6 : 2;
    for (int k = 0; k < count; ++k) {
      if (up == 'A' && (k == 3 || k == 4)) {
        auto f = flag(cmd);
        if (!f) return std::unexpected(f.error());
        v.push_back(*f ? 1.0 : 0.0);
        continue;
      }
      auto n = number(cmd);
      if (!n) return std::unexpected(n.error());
      v.push_back(*n);
    }
    switch (up) {
      case 'M': {
        // A new subpath starts where the previous one was closed, or ended.
        const Point2 p{coord(v[0], at_.x), coord(v[1], at_.y)};
        out_.push_back(SvgSubpath{.column = cmd_column_});
        add(p);
        start_ = p;
        return {};
      }
      case 'L':
        return line({coord(v[0], at_.x), coord(v[1], at_.y)});
      case 'H':
        return line({coord(v[0], at_.x), at_.y});
      case 'V':
        return line({at_.x, coord(v[0], at_.y)});
      case 'C':
        return cubic({coord(v[0], at_.x), coord(v[1], at_.y)},
                     {coord(v[2], at_.x), coord(v[3], at_.y)},
                     {coord(v[4], at_.x), coord(v[5], at_.y)});
      default:
        return arc(v[0], v[1], v[2], v[3] != 0, v[4] != 0,
                   {coord(v[5], at_.x), coord(v[6], at_.y)});
    }
  }
  Result<void> line(Point2 p) {
    if (out_.back().closed) reopen();
    add(p);
    return {};
  }
  // A drawing command after Z starts a new subpath at the closed one's start (SVG 1.1 §8.3.3).
  void reopen() {
    out_.push_back(SvgSubpath{.column = cmd_column_});
    add(start_);
  }
  Result<void> cubic(Point2 c1, Point2 c2, Point2 p3) {
    if (out_.back().closed) reopen();
    const Point2 p0 = at_;
    const double dd = std::max(std::hypot(p0.x - 2 * c1.x + c2.x, p0.y - 2 * c1.y + c2.y),
                               std::hypot(c1.x - 2 * c2.x + p3.x, c1.y - 2 * c2.y + p3.y));
    // Uniform chords: the deviation is at most 3/4 · dd / n² (de Casteljau's second differences).
    const int n = std::clamp(static_cast<int>(std::ceil(std::sqrt(0.75 * dd / o_.tolerance_mm))), 1,
                             kMaxChords);
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n, s = 1 - t;
      const double a = s * s * s, b = 3 * s * s * t, c = 3 * s * t * t, e = t * t * t;
      add({a * p0.x + b * c1.x + c * c2.x + e * p3.x, a * p0.y + b * c1.y + c * c2.y + e * p3.y});
    }
    return {};
  }
  Result<void> arc(double rx, double ry, double phi_deg, bool large, bool sweep, Point2 p2) {
    if (out_.back().closed) reopen();
    const Point2 p1 = at_;
    rx = std::abs(rx), ry = std::abs(ry);
    if ((p1.x == p2.x && p1.y == p2.y)) return {};  // F.6.2: same end points, no arc
    if (rx == 0 || ry == 0) return line(p2);        // F.6.2: a zero radius is a line
    const double phi = phi_deg * std::numbers::pi / 180, cp = std::cos(phi), sp = std::sin(phi);
    const double hx = (p1.x - p2.x) / 2, hy = (p1.y - p2.y) / 2;
    const double x1 = cp * hx + sp * hy, y1 = -sp * hx + cp * hy;  // F.6.5.1
    const double lambda = x1 * x1 / (rx * rx) + y1 * y1 / (ry * ry);
    if (lambda > 1) rx *= std::sqrt(lambda), ry *= std::sqrt(lambda);  // F.6.6.2
    const double num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1;
    const double den = rx * rx * y1 * y1 + ry * ry * x1 * x1;
    const double k = (large != sweep ? 1 : -1) * std::sqrt(std::max(0.0, num / den));
    const double cx1 = k * rx * y1 / ry, cy1 = -k * ry * x1 / rx;  // F.6.5.2
    const double cx = cp * cx1 - sp * cy1 + (p1.x + p2.x) / 2,
                 cy = sp * cx1 + cp * cy1 + (p1.y + p2.y) / 2;
    const double t1 = std::atan2((y1 - cy1) / ry, (x1 - cx1) / rx);
    double dt = std::atan2((-y1 - cy1) / ry, (-x1 - cx1) / rx) - t1;
    if (sweep && dt < 0) dt += 2 * std::numbers::pi;
    if (!sweep && dt > 0) dt -= 2 * std::numbers::pi;
    const double r = std::max(rx, ry);
    const double step = 2 * std::acos(std::clamp(1 - o_.tolerance_mm / r, -1.0, 1.0));
    const int n =
        std::clamp(static_cast<int>(std::ceil(std::abs(dt) / std::max(step, 1e-9))), 1, kMaxChords);
    for (int j = 1; j < n; ++j) {
      const double t = t1 + dt * j / n, ex = rx * std::cos(t), ey = ry * std::sin(t);
      add({cp * ex - sp * ey + cx, sp * ex + cp * ey + cy});
    }
    add(p2);  // the exact end point
    return {};
  }

  std::string_view d_;
  SvgPathOptions o_;
  std::size_t i_ = 0;
  int cmd_column_ = 1;  // 1-based column of the current command letter
  Point2 at_{}, start_{};
  std::vector<SvgSubpath> out_;
};

// The value of attribute `name` inside the tag text [b, e), and its offset; npos when absent.
std::size_t attribute(std::string_view svg, std::size_t b, std::size_t e, std::string_view name,
                      std::string_view& value) {
  for (std::size_t k = b; k + name.size() + 2 < e; ++k) {
    if (svg.compare(k, name.size(), name) != 0 ||
        !std::isspace(static_cast<unsigned char>(svg[k - 1])))
      continue;
    std::size_t q = k + name.size();
    while (q < e && std::isspace(static_cast<unsigned char>(svg[q]))) ++q;
    if (q >= e || svg[q] != '=') continue;
    ++q;
    while (q < e && std::isspace(static_cast<unsigned char>(svg[q]))) ++q;
    if (q >= e || (svg[q] != '"' && svg[q] != '\'')) continue;
    const std::size_t close = svg.find(svg[q], q + 1);
    if (close == std::string_view::npos || close > e) return std::string_view::npos;
    value = svg.substr(q + 1, close - q - 1);
    return q + 1;
  }
  return std::string_view::npos;
}

}  // namespace

Result<std::vector<SvgSubpath>> parse_svg_path(std::string_view d, const SvgPathOptions& options) {
  if (!std::isfinite(options.tolerance_mm) || options.tolerance_mm <= 0)
    return fail(ErrorCode::invalid_argument, "SVG path tolerance_mm must be > 0");
  return PathParser(d, options).run();
}

Result<std::vector<SvgSubpath>> parse_svg_document(std::string_view svg, const std::string& source,
                                                   const SvgPathOptions& options) {
  std::vector<SvgSubpath> all;
  bool any = false;
  for (std::size_t k = svg.find("<path"); k != std::string_view::npos;
       k = svg.find("<path", k + 5)) {
    const char after = k + 5 < svg.size() ? svg[k + 5] : '>';
    if (!std::isspace(static_cast<unsigned char>(after)) && after != '/' && after != '>') continue;
    const std::size_t end = svg.find('>', k);
    if (end == std::string_view::npos) {
      const auto pos = text_position(svg, k + 1);
      return fail(ErrorCode::bad_format, "unterminated <path> element", source, pos.line,
                  pos.column);
    }
    std::string_view d;
    const std::size_t at = attribute(svg, k, end, "d", d);
    if (at == std::string_view::npos) {
      const auto pos = text_position(svg, k + 1);
      return fail(ErrorCode::bad_format, "<path> element without a d attribute", source, pos.line,
                  pos.column);
    }
    any = true;
    auto parsed = parse_svg_path(d, options);
    if (!parsed) {
      Error e = parsed.error();
      const auto pos = text_position(svg, at + static_cast<std::size_t>(std::max(e.column, 1)));
      e.file = source, e.line = pos.line, e.column = pos.column;
      return std::unexpected(std::move(e));
    }
    for (auto& s : *parsed) {
      s.column = text_position(svg, at + static_cast<std::size_t>(s.column)).column;
      all.push_back(std::move(s));
    }
  }
  if (!any)
    return fail(ErrorCode::bad_format, "no <path d=\"...\"> element in the SVG document", source);
  return all;
}

Result<Outline> outline_of_subpaths(const std::vector<SvgSubpath>& subpaths,
                                    const std::string& source) {
  std::vector<std::vector<Point2>> lines;
  for (const auto& s : subpaths) {
    if (s.points.size() < 2) continue;  // a lone moveto draws nothing
    const bool meets = s.points.front() == s.points.back();
    if (!s.closed && !meets) {
      Error e{ErrorCode::invalid_argument,
              "the subpath starting at column " + std::to_string(s.column) +
                  " is open: V-carving needs closed outlines (end it with Z)"};
      e.file = source;
      return std::unexpected(std::move(e));
    }
    auto pts = s.points;
    pts.push_back(pts.front());
    lines.push_back(std::move(pts));
  }
  auto outline = outline_from_polylines(lines);
  if (!outline) {
    Error e = outline.error();
    e.file = source;
    return std::unexpected(std::move(e));
  }
  return outline;
}

}  // namespace basso::cam
