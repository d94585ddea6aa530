// Error-map picture: carved - target in colour, with a legend strip drawn in a tiny bitmap font.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "basso/cam/simulate/dry_run_output.h"
#include "simulate/dry_run_sampling.h"

namespace basso::cam {
namespace {

using Colour = std::array<std::uint8_t, 3>;

Colour mix(Colour a, Colour b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  Colour c;
  for (std::size_t i = 0; i < 3; ++i)
    c[i] = static_cast<std::uint8_t>(std::lround(a[i] + (b[i] - a[i]) * t));
  return c;
}

// 3 x 5 glyphs, one row per 3 bits (MSB left).
const std::uint8_t* glyph(char ch) {
  struct G {
    char c;
    std::uint8_t rows[5];
  };
  static const G glyphs[] = {
      {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}}, {'2', {7, 1, 7, 4, 7}},
      {'3', {7, 1, 7, 1, 7}}, {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 7, 1, 7}},
      {'6', {7, 4, 7, 5, 7}}, {'7', {7, 1, 1, 1, 1}}, {'8', {7, 5, 7, 5, 7}},
      {'9', {7, 5, 7, 1, 7}}, {'.', {0, 0, 0, 0, 2}}, {'-', {0, 0, 7, 0, 0}},
      {'+', {0, 2, 7, 2, 0}}, {'m', {0, 0, 7, 7, 5}}, {'g', {3, 5, 7, 1, 6}},
      {'o', {0, 7, 5, 5, 7}}, {'u', {0, 5, 5, 5, 7}}, {'e', {0, 7, 7, 4, 7}},
      {'n', {0, 6, 5, 5, 5}}, {'t', {2, 7, 2, 2, 3}}, {'a', {0, 3, 5, 5, 3}},
      {'r', {0, 5, 6, 4, 4}}, {'s', {0, 3, 6, 3, 6}}, {'c', {0, 7, 4, 4, 7}},
      {'k', {4, 5, 6, 5, 5}}, {'l', {6, 2, 2, 2, 7}}, {'f', {3, 2, 7, 2, 2}},
      {'<', {1, 2, 4, 2, 1}}, {'=', {0, 7, 0, 7, 0}},
  };
  for (const G& g : glyphs)
    if (g.c == ch) return g.rows;
  return nullptr;
}

// Draws text with its top-left corner at (row, col), each font pixel `scale` image pixels.
void draw_text(RgbImage& img, int row, int col, std::string_view text, int scale = 2) {
  for (char ch : text) {
    if (const std::uint8_t* g = glyph(ch))
      for (int gy = 0; gy < 5; ++gy)
        for (int gx = 0; gx < 3; ++gx)
          if (g[gy] & (4 >> gx))
            for (int sy = 0; sy < scale; ++sy)
              for (int sx = 0; sx < scale; ++sx) {
                const int r = row + gy * scale + sy, c = col + gx * scale + sx;
                if (r >= 0 && r < img.rows && c >= 0 && c < img.cols) {
                  std::uint8_t* p = img.at(r, c);
                  p[0] = p[1] = p[2] = 0;
                }
              }
    col += 4 * scale;
  }
}

int text_width(std::string_view text, int scale = 2) {
  return static_cast<int>(text.size()) * 4 * scale;
}

std::string mm(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.2fmm", v);
  return buf;
}

}  // namespace

Colour error_colour(double diff, double tol, double scale) {
  static constexpr Colour green{60, 170, 75}, orange{255, 170, 60}, red{200, 0, 0};
  static constexpr Colour light_blue{150, 200, 255}, blue{0, 40, 170};
  if (std::abs(diff) <= tol) return green;
  const double span = std::max(scale - tol, 1e-12);
  if (diff < 0) return mix(orange, red, (-diff - tol) / span);
  return mix(light_blue, blue, (diff - tol) / span);
}

Result<RgbImage> error_map_image(const Heightfield& carved, const Heightfield& target, double tol,
                                 double scale) {
  if (carved.empty() || target.empty() || !(target.pitch_mm > 0))
    return fail(ErrorCode::invalid_argument, "error map needs a carved stock and a target");
  if (!(tol >= 0)) return fail(ErrorCode::invalid_argument, "tolerance must be >= 0");
  std::vector<double> diff(carved.size(), std::nan(""));
  double largest = 0.0;
  for (int r = 0; r < carved.rows; ++r)
    for (int c = 0; c < carved.cols; ++c)
      if (auto t = detail::sample_bilinear(target, carved.x_mm(c), carved.y_mm(r))) {
        const double d = carved.at(r, c) - *t;
        diff[carved.index(r, c)] = d;
        largest = std::max(largest, std::abs(d));
      }
  if (!(scale > 0)) scale = std::max(4.0 * tol, largest);
  if (!(scale > tol)) scale = tol + 0.01;
  const int legend = 44;
  RgbImage img;
  img.rows = carved.rows + legend;
  img.cols = std::max(carved.cols, 240);
  img.pixels.assign(static_cast<std::size_t>(img.rows) * img.cols * 3, 255);
  for (int r = 0; r < carved.rows; ++r)
    for (int c = 0; c < carved.cols; ++c) {
      const double d = diff[carved.index(carved.rows - 1 - r, c)];
      const Colour colour = std::isnan(d) ? Colour{128, 128, 128} : error_colour(d, tol, scale);
      std::copy(colour.begin(), colour.end(), img.at(r, c));
    }
  // Legend: a bar from -scale (gouge) through green (+-tolerance) to +scale (stock left).
  const int bar_top = carved.rows + 4, bar_h = 12, x0 = 10, x1 = img.cols - 10;
  for (int c = x0; c < x1; ++c) {
    const double d = -scale + 2.0 * scale * (c - x0) / std::max(1, x1 - x0 - 1);
    const Colour colour = error_colour(d, tol, scale);
    for (int r = bar_top; r < bar_top + bar_h; ++r)
      std::copy(colour.begin(), colour.end(), img.at(r, c));
  }
  const int text_row = bar_top + bar_h + 4;
  draw_text(img, text_row, x0, mm(-scale));
  const std::string mid = "0 <=" + mm(tol).substr(1);
  draw_text(img, text_row, (x0 + x1 - text_width(mid)) / 2, mid);
  draw_text(img, text_row, x1 - text_width(mm(scale)), mm(scale));
  draw_text(img, text_row + 13, x0, "gouge");
  draw_text(img, text_row + 13, (x0 + x1 - text_width("on target")) / 2, "on target");
  draw_text(img, text_row + 13, x1 - text_width("stock left"), "stock left");
  return img;
}

}  // namespace basso::cam
