// Sunken reliefs (sunken_relief.h): engraved lines (§5.4) and the smooth sunken relief (§5.5).
#include "basso/core/sunken_relief.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "basso/core/poisson.h"
#include "sunken_terms.h"

namespace basso {
namespace {

using detail::Field;
using detail::SunkenProblem;

std::unexpected<Error> bad(const char* field, std::string message) {
  Error e{ErrorCode::invalid_argument, std::string(field) + " " + std::move(message)};
  e.field = field;
  return std::unexpected(e);
}

void light(double az_deg, double el_deg, double& lx, double& ly, double& lz) {
  const double az = az_deg * std::numbers::pi / 180, el = el_deg * std::numbers::pi / 180;
  lx = std::sin(az) * std::cos(el), ly = std::cos(az) * std::cos(el), lz = std::sin(el);
}

// Edge weights (both ends inside), the attenuated and the line target gradients.
void set_edges(SunkenProblem& p, const GrayImage& lines, int radius) {
  const std::size_t n = p.size(), w = static_cast<std::size_t>(p.cols);
  p.ex.assign(n, 0), p.ey.assign(n, 0), p.wx.assign(n, 0), p.wy.assign(n, 0);
  std::vector<std::uint8_t> near(n, 0);  // stroke neighbourhood: L >= 0.5 dilated by radius
  for (int r = 0; r < p.rows; ++r)
    for (int c = 0; c < p.cols; ++c) {
      if (lines.at(r, c) < 0.5f) continue;
      for (int dr = -radius; dr <= radius; ++dr)
        for (int dc = -radius; dc <= radius; ++dc) {
          const int rr = r + dr, cc = c + dc;
          if (rr >= 0 && cc >= 0 && rr < p.rows && cc < p.cols &&
              dr * dr + dc * dc <= radius * radius)
            near[static_cast<std::size_t>(rr) * w + static_cast<std::size_t>(cc)] = 1;
        }
    }
  for (std::size_t i = 0; i < n; ++i) {
    const int c = static_cast<int>(i % w), r = static_cast<int>(i / w);
    if (c + 1 < p.cols && p.figure[i] && p.figure[i + 1])
      p.ex[i] = 1, p.wx[i] = near[i] || near[i + 1];
    if (r + 1 < p.rows && p.figure[i] && p.figure[i + w])
      p.ey[i] = 1, p.wy[i] = near[i] || near[i + w];
  }
}

// Fattal attenuation of ∇z, integrated once to scale it to depth_range·h_max; returns the start
// point: that integral with its top at 0 (clamped to the box, 0 outside).
Result<Field> set_depth_target(SunkenProblem& p, const Heightfield& depth,
                               const SunkenReliefOptions& o) {
  const std::size_t n = p.size();
  Field z(depth.heights.begin(), depth.heights.end());
  p.depth_gx.resize(n), p.depth_gy.resize(n);
  detail::forward_x(p, z.data(), p.depth_gx.data());
  detail::forward_y(p, z.data(), p.depth_gy.data());
  double mean = 0, count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    p.depth_gx[i] *= p.ex[i], p.depth_gy[i] *= p.ey[i];
    const double g = std::hypot(p.depth_gx[i], p.depth_gy[i]);
    if (p.ex[i] || p.ey[i]) mean += g, ++count;
  }
  const double alpha = o.alpha * (count > 0 ? mean / count : 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double g = std::hypot(p.depth_gx[i], p.depth_gy[i]);
    const double a =
        g > 0 && alpha > 0 ? (alpha / g) * std::pow(g / alpha, o.beta) : 0.0;  // Fattal 2002 eq. 4
    p.depth_gx[i] *= a, p.depth_gy[i] *= a;
  }
  GradientField gf{p.rows, p.cols, {}, {}};
  gf.gx.assign(p.depth_gx.begin(), p.depth_gx.end());
  gf.gy.assign(p.depth_gy.begin(), p.depth_gy.end());
  auto div = divergence(gf);
  if (!div) return std::unexpected(div.error());
  auto u = solve_poisson_neumann(p.rows, p.cols, *div, {.threads = o.threads, .cancel = o.cancel});
  if (!u) return std::unexpected(u.error());
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < n; ++i)
    if (p.figure[i]) lo = std::min(lo, double((*u)[i])), hi = std::max(hi, double((*u)[i]));
  const double range = hi - lo, s = range > 1e-12 ? o.depth_range * o.depth_mm / range : 0.0;
  for (std::size_t i = 0; i < n; ++i) p.depth_gx[i] *= s, p.depth_gy[i] *= s;
  Field h(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    if (p.figure[i]) h[i] = std::clamp(((*u)[i] - hi) * s, -o.depth_mm, 0.0);
  return h;
}

void project(const SunkenProblem& p, Field& h) {
  for (std::size_t i = 0; i < p.size(); ++i)
    h[i] = p.figure[i] ? std::clamp(h[i], -p.h_max, 0.0) : 0.0;
}

}  // namespace

Result<Heightfield> engraved_line_relief(const GrayImage& lines, double depth_mm, double pitch_mm) {
  if (!std::isfinite(depth_mm) || depth_mm <= 0) return bad("depth_mm", "must be > 0");
  if (!std::isfinite(pitch_mm) || pitch_mm <= 0) return bad("pitch_mm", "must be > 0");
  if (lines.rows < 1 || lines.cols < 1 || lines.values.size() != lines.size())
    return fail(ErrorCode::invalid_argument, "engraved-line relief of an empty line image");
  Heightfield out(lines.rows, lines.cols, pitch_mm, 0.0f);
  out.mask = lines.mask;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const float v = lines.values[i];
    if (!(v >= 0.0f && v <= 1.0f))
      return fail(ErrorCode::invalid_argument, "line image values must be in [0, 1]");
    out.heights[i] =
        v > 0.0f ? static_cast<float>(-depth_mm * v) : 0.0f;  // eq. 5.6: background exactly 0
  }
  return out;
}

Result<void> validate(const SunkenReliefOptions& o) {
  if (!(o.depth_mm > 0 && std::isfinite(o.depth_mm))) return bad("depth_mm", "must be > 0");
  if (!(o.depth_range > 0 && o.depth_range <= 1)) return bad("depth_range", "must be in (0, 1]");
  if (!(o.line_depth >= 0 && o.line_depth <= 1)) return bad("line_depth", "must be in [0, 1]");
  for (auto [w, name] : {std::pair{o.w_depth, "w_depth"},
                         {o.w_shading, "w_shading"},
                         {o.w_line, "w_line"},
                         {o.w_height, "w_height"}})
    if (!(w >= 0 && std::isfinite(w))) return bad(name, "must be >= 0");
  if (!(o.alpha > 0 && std::isfinite(o.alpha))) return bad("alpha", "must be > 0");
  if (!(o.beta > 0 && o.beta <= 1)) return bad("beta", "must be in (0, 1]");
  if (!(o.light_elevation_deg > 0 && o.light_elevation_deg <= 90))
    return bad("light_elevation_deg", "must be in (0, 90]");
  if (!std::isfinite(o.light_azimuth_deg)) return bad("light_azimuth_deg", "must be finite");
  if (o.line_radius_px < 0 || o.line_radius_px > 32)
    return bad("line_radius_px", "must be in [0, 32]");
  if (o.outer_steps < 1 || o.outer_steps > 100) return bad("outer_steps", "must be in [1, 100]");
  if (o.admm_steps < 1 || o.admm_steps > 100) return bad("admm_steps", "must be in [1, 100]");
  if (o.cg_steps < 1 || o.cg_steps > 1000) return bad("cg_steps", "must be in [1, 1000]");
  if (!(o.rho >= 0 && std::isfinite(o.rho))) return bad("rho", "must be >= 0");
  return {};
}

std::vector<float> lambert_shading(const Heightfield& f, double az, double el) {
  SunkenProblem p;
  p.rows = f.rows, p.cols = f.cols, p.pitch = f.pitch_mm;
  light(az, el, p.lx, p.ly, p.lz);
  const Field s = detail::shading(p, Field(f.heights.begin(), f.heights.end()));
  std::vector<float> out(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) out[i] = static_cast<float>(std::max(0.0, s[i]));
  return out;
}

Result<SunkenRelief> smooth_sunken_relief(const Heightfield& depth, const GrayImage& lines,
                                          const SunkenReliefOptions& o) {
  if (auto ok = validate(o); !ok) return std::unexpected(ok.error());
  if (depth.rows < 2 || depth.cols < 2 || depth.heights.size() != depth.size())
    return fail(ErrorCode::invalid_argument, "the depth field needs at least 2 x 2 samples");
  if (lines.rows != depth.rows || lines.cols != depth.cols || lines.values.size() != lines.size())
    return fail(ErrorCode::invalid_argument, "the line image must have the depth field's size");
  SunkenProblem p;
  p.rows = depth.rows, p.cols = depth.cols, p.pitch = depth.pitch_mm, p.h_max = o.depth_mm;
  p.figure = depth.has_mask() ? depth.mask : std::vector<std::uint8_t>(depth.size(), 1);
  std::size_t inside = 0;
  for (auto m : p.figure) inside += m != 0;
  if (inside == 0)
    return fail(ErrorCode::invalid_argument,
                "the depth field's mask has no figure sample: nothing to carve");
  light(o.light_azimuth_deg, o.light_elevation_deg, p.lx, p.ly, p.lz);
  set_edges(p, lines, o.line_radius_px);
  auto start = set_depth_target(p, depth, o);
  if (!start) return std::unexpected(start.error());
  // Model shading gradients and the line target, on inside edges only.
  const Field model = detail::shading(p, Field(depth.heights.begin(), depth.heights.end()));
  const std::size_t n = p.size();
  p.shade_gx.resize(n), p.shade_gy.resize(n), p.line_gx.resize(n), p.line_gy.resize(n);
  detail::forward_x(p, model.data(), p.shade_gx.data());
  detail::forward_y(p, model.data(), p.shade_gy.data());
  Field engraved(n);
  for (std::size_t i = 0; i < n; ++i) engraved[i] = -o.line_depth * o.depth_mm * lines.values[i];
  detail::forward_x(p, engraved.data(), p.line_gx.data());
  detail::forward_y(p, engraved.data(), p.line_gy.data());
  double n_edges = 0, n_line = 0;
  for (std::size_t i = 0; i < n; ++i) n_edges += p.ex[i] + p.ey[i], n_line += p.wx[i] + p.wy[i];
  p.n_d = std::max(1.0, n_edges), p.n_w = std::max(1.0, n_line),
  p.n_h = static_cast<double>(inside);
  p.c_d = o.w_depth / p.n_d, p.c_l = o.w_shading / p.n_d, p.c_w = o.w_line / p.n_w,
  p.c_h = o.w_height / p.n_h;

  Field h = std::move(*start);
  SunkenRelief out;
  detail::linearise_shading(p, h);
  out.initial = detail::energies(p, h);
  double rho = o.rho;
  if (rho <= 0) {
    double mean_s2 = 0;
    for (double v : p.inv_s) mean_s2 += v * v;
    rho = p.c_d + p.c_l * (p.lx * p.lx + p.ly * p.ly) * mean_s2 / static_cast<double>(n) + p.c_w;
  }
  SunkenEnergies best = out.initial;
  // The scaled ADMM dual u is kept from one outer step to the next (warm start): the box and its
  // active set change little when the shading is re-linearised.
  Field u(n, 0.0), rhs(n);
  detail::SunkenPcg solver(p.rows, p.cols, o.threads);
  for (int step = 1; step <= o.outer_steps; ++step) {
    const Field b = detail::gradient_rhs(p);
    solver.linearise(p, rho);
    Field x = h, z = h;
    for (int k = 0; k < o.admm_steps; ++k) {
      if (o.cancel.cancelled()) return fail(ErrorCode::cancelled, "sunken relief cancelled");
      for (std::size_t i = 0; i < n; ++i) rhs[i] = b[i] + rho * (z[i] - u[i]);
      solver.solve(rhs, x, o.cg_steps);
      for (std::size_t i = 0; i < n; ++i) z[i] = x[i] + u[i];
      project(p, z);
      for (std::size_t i = 0; i < n; ++i) u[i] += x[i] - z[i];
    }
    // Accept the feasible iterate z only if the true energy does not rise (else halve the step).
    Field trial = z;
    SunkenEnergies e = detail::energies(p, trial);
    for (int half = 0; half < 6 && e.total > best.total; ++half) {
      for (std::size_t i = 0; i < n; ++i) trial[i] = 0.5 * (trial[i] + h[i]);
      e = detail::energies(p, trial);
    }
    if (e.total <= best.total) h = std::move(trial), best = e;
    out.energies.push_back(best);
    if (o.log) o.log(step, best);
    detail::linearise_shading(p, h);
  }
  out.relief = Heightfield(p.rows, p.cols, p.pitch, 0.0f);
  out.relief.origin_x_mm = depth.origin_x_mm, out.relief.origin_y_mm = depth.origin_y_mm;
  out.relief.mask = p.figure;
  for (std::size_t i = 0; i < n; ++i) out.relief.heights[i] = static_cast<float>(h[i]);
  return out;
}

}  // namespace basso
