#pragma once
// SVG path data (the `d` attribute, SVG 1.1 §8.3) → polylines in mm, for V-carving outlines.
// Commands: M m L l H h V v A a C c Z z (absolute and relative, implicit repeats, packed numbers
// such as "1-2.5.5" and packed arc flags). Arcs (endpoint parameterisation, SVG 1.1 F.6.5, with
// out-of-range radii scaled up as F.6.6 says) and cubic Béziers are flattened into chords within
// `tolerance_mm`. Coordinates are taken as millimetres; SVG's y axis points down, so with
// `flip_y` (the default) y is negated to give machine coordinates (y up).

#include <string>
#include <string_view>
#include <vector>

#include "basso/base/error.h"
#include "basso/cam/strategy/vcarve.h"

namespace basso::cam {

struct SvgPathOptions {
  double tolerance_mm = 0.005;  // largest chord deviation from arcs and curves, mm (> 0)
  bool flip_y = true;           // negate y (SVG y down → machine y up)
};

// One subpath: its points in order, and whether it was closed with Z (or ends where it starts).
struct SvgSubpath {
  std::vector<Point2> points;
  bool closed = false;
  int column = 0;  // 1-based column of its M command in the path data, for messages
};

// Parses path data. Errors: parse_error with the column of the offending character ("expected a
// number after 'L'", "unknown command 'Q'"), unsupported for S/Q/T commands.
Result<std::vector<SvgSubpath>> parse_svg_path(std::string_view d,
                                               const SvgPathOptions& options = {});

// Every subpath of every <path d="..."> element of an SVG document, in document order. Errors as
// parse_svg_path with the line and column in the document; bad_format when there is no <path>.
Result<std::vector<SvgSubpath>> parse_svg_document(std::string_view svg,
                                                   const std::string& source = {},
                                                   const SvgPathOptions& options = {});

// The closed outline for V-carving: every subpath must be closed; an open one is an
// invalid_argument error naming its column ("subpath at column 12 is open: end it with Z").
Result<Outline> outline_of_subpaths(const std::vector<SvgSubpath>& subpaths,
                                    const std::string& source = {});

}  // namespace basso::cam
