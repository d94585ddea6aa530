// make_bas_relief and validate (basso/core/bas_relief.h): input checks, the optional bilateral
// and Gaussian pre-smoothing, the noise estimate, the linear baseline, and step 6 of Wang 2011
// ch. 3 — map to [0, 1] (robust or min/max), gamma (eq. 3.8), scale to the depth, background at
// the base level — then the tool-aware closing.

#include "basso/core/bas_relief.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "dct_poisson.h"
#include "fast_math.h"
#include "gradient_relief.h"
#include "parallel_rows.h"
#include "smoothing.h"
#include "tool_reach.h"

namespace basso {
namespace {

// Concatenates its arguments as an ostream would print them (GCC 12 has no std::format).
template <class... Parts>
std::string text(const Parts&... parts) {
  std::ostringstream out;
  (out << ... << parts);
  return out.str();
}

std::unexpected<Error> bad_option(const char* field, double value, const char* range) {
  auto e = fail(ErrorCode::invalid_argument, text(field, " is ", value, ", must be ", range));
  e.error().field = field;
  return e;
}

// The first out-of-range field, or nothing.
std::optional<std::unexpected<Error>> check(const BasReliefOptions& o) {
  struct Positive {
    const char* field;
    double value;
    double max;  // inclusive upper bound
    const char* range;
  };
  constexpr double inf = std::numeric_limits<double>::infinity();
  const Positive positives[] = {
      {"alpha_ratio", o.alpha_ratio, inf, "> 0"},
      {"beta", o.beta, 1.0, "in (0, 1]"},
      {"noise_threshold", o.noise_threshold, inf, "> 0"},
      {"sigma_px", o.sigma_px, 100.0, "in (0, 100]"},
      {"gamma", o.gamma, inf, "> 0"},
      {"depth_mm", o.depth_mm, inf, "> 0"},
      {"silhouette_threshold", o.silhouette_threshold, inf, "> 0"},
      {"bilateral_sigma_space_px", o.bilateral_sigma_space_px, 50.0, "in (0, 50]"},
      {"bilateral_sigma_gray", o.bilateral_sigma_gray, inf, "> 0"},
      {"pitch_mm", o.pitch_mm, inf, "> 0"},
      {"base_sigma_px", o.base_sigma_px, 1000.0, "in (0, 1000]"},
      {"picture_scale", o.picture_scale, 1000.0, "in (0, 1000]"},
  };
  for (const Positive& p : positives)
    if (!std::isfinite(p.value) || !(p.value > 0.0) || p.value > p.max)
      return bad_option(p.field, p.value, p.range);
  if (!std::isfinite(o.lambda) || o.lambda < 0.0) return bad_option("lambda", o.lambda, ">= 0");
  struct Bounded {
    const char* field;
    double value, min, max;
    bool open_min, open_max;
    const char* range;
  };
  const Bounded bounded[] = {
      {"tail_percent", o.tail_percent, 0.0, 25.0, true, true, "in (0, 25)"},
      {"presmooth_sigma_px", o.presmooth_sigma_px, 0.0, 20.0, false, false, "in [0, 20]"},
      {"noise_floor_factor", o.noise_floor_factor, 0.0, 100.0, false, false, "in [0, 100]"},
      {"tool_radius_mm", o.tool_radius_mm, 0.0, 1000.0, false, false, "in [0, 1000]"},
      {"base_gain", o.base_gain, 0.0, 1.0, false, false, "in [0, 1]"},
  };
  for (const Bounded& b : bounded) {
    const bool low_ok = b.open_min ? b.value > b.min : b.value >= b.min;
    const bool high_ok = b.open_max ? b.value < b.max : b.value <= b.max;
    if (!std::isfinite(b.value) || !low_ok || !high_ok)
      return bad_option(b.field, b.value, b.range);
  }
  if (o.scaling != DepthScaling::robust && o.scaling != DepthScaling::min_max)
    return bad_option("scaling", static_cast<double>(static_cast<int>(o.scaling)),
                      "robust or min_max");
  if (o.threads < 0 || o.threads > 256) return bad_option("threads", o.threads, "in [0, 256]");
  if (o.mode != ReliefMode::gradient && o.mode != ReliefMode::linear && o.mode != ReliefMode::depth)
    return bad_option("mode", static_cast<double>(static_cast<int>(o.mode)),
                      "gradient, linear or depth");
  return std::nullopt;
}

std::optional<std::unexpected<Error>> check(const GrayImage& image) {
  auto bad = [](std::string message) {
    auto e = fail(ErrorCode::invalid_argument, std::move(message));
    e.error().field = "image";
    return e;
  };
  if (image.rows < 1 || image.cols < 1)
    return bad(text("image is ", image.rows, " x ", image.cols, ", must have at least one pixel"));
  const std::size_t samples =
      static_cast<std::size_t>(image.rows) * static_cast<std::size_t>(image.cols);
  if (image.values.size() != samples)
    return bad(text("image holds ", image.values.size(), " values for ", image.rows, " x ",
                    image.cols, " pixels"));
  if (!image.mask.empty() && image.mask.size() != samples)
    return bad(text("image mask holds ", image.mask.size(), " values for ", image.rows, " x ",
                    image.cols, " pixels"));
  if (!std::all_of(image.values.begin(), image.values.end(),
                   [](float v) { return std::isfinite(v); }))
    return bad("image holds NaN or infinite gray values");
  return std::nullopt;
}

struct Range {
  float min = std::numeric_limits<float>::infinity();
  float max = -std::numeric_limits<float>::infinity();
};

// Smallest and largest of u[begin, end) (over mask != 0 when a mask is given), in kLanes
// independent minima / maxima so that GCC vectorises the loop.
BASSO_VECTOR_CLONES
Range span_range(const float* u, const std::uint8_t* mask, std::size_t begin, std::size_t end) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  constexpr std::size_t lanes = detail::kLanes;
  float lo[lanes], hi[lanes];
  for (std::size_t k = 0; k < lanes; ++k) lo[k] = inf, hi[k] = -inf;
  std::size_t i = begin;
  for (; i + lanes <= end; i += lanes)
    for (std::size_t k = 0; k < lanes; ++k) {
      const bool in = mask == nullptr || mask[i + k] != 0;
      lo[k] = detail::min_value(lo[k], in ? u[i + k] : inf);
      hi[k] = detail::max_value(hi[k], in ? u[i + k] : -inf);
    }
  for (; i < end; ++i) {
    const bool in = mask == nullptr || mask[i] != 0;
    lo[0] = detail::min_value(lo[0], in ? u[i] : inf);
    hi[0] = detail::max_value(hi[0], in ? u[i] : -inf);
  }
  for (std::size_t k = 1; k < lanes; ++k) {
    lo[0] = detail::min_value(lo[0], lo[k]);
    hi[0] = detail::max_value(hi[0], hi[k]);
  }
  return {lo[0], hi[0]};
}

// Smallest and largest value over the part.
Range part_range(const float* u, const std::uint8_t* mask, int rows, int cols, int workers) {
  std::vector<Range> ranges(static_cast<std::size_t>(workers));
  detail::parallel_rows(rows, workers, [&](int r0, int r1, int w) {
    ranges[static_cast<std::size_t>(w)] = span_range(u, mask, static_cast<std::size_t>(r0) * cols,
                                                     static_cast<std::size_t>(r1) * cols);
  });
  Range all;
  for (const Range& r : ranges) all = {std::min(all.min, r.min), std::max(all.max, r.max)};
  return all;
}

// Step 6's map u → n ∈ [0, 1]. min_max: n = (u − low)·scale with low/high the extremes.
// robust: t = (u − low)·scale with low/high the tail percentiles; n = m + (1 − 2m)·t inside
// [0, 1], tails m·2^(c·t) and 1 − m·2^(−c(t − 1)) with c = (1 − 2m)/(m ln 2) (value and slope
// continuous), then stretched by (n − n_lo)·n_scale so that the part's extremes map to 0 and 1.
struct Mapping {
  float low = 0, scale = 0;
  float u_min = 0, u_max = 0;  // the part's extremes: exactly 0 and 1
  bool robust = false;
  float margin = 0.05f, tail_rate = 0, n_lo = 0, n_scale = 1;
};

// min_max's map: t clamped to [0, 1], the highest sample exactly 1.
inline float map_min_max(float u, const Mapping& m) {
  const float t = (u - m.low) * m.scale;
  return u >= m.u_max ? 1.0f : detail::clamp_value(t, 0.0f, 1.0f);
}

// robust's map, branch-free (both tails are computed, one is selected).
inline float map_robust(float u, const Mapping& m) {
  const float t = (u - m.low) * m.scale;
  const float below = m.margin * detail::fast_exp2(m.tail_rate * detail::min_value(t, 0.0f));
  const float above =
      1.0f - m.margin * detail::fast_exp2(-m.tail_rate * detail::max_value(t - 1.0f, 0.0f));
  const float inside = m.margin + (1.0f - 2.0f * m.margin) * t;
  const float n = t < 0.0f ? below : (t > 1.0f ? above : inside);
  const float stretched = detail::clamp_value((n - m.n_lo) * m.n_scale, 0.0f, 1.0f);
  return u >= m.u_max ? 1.0f : (u <= m.u_min ? 0.0f : stretched);
}

inline float map_value(float u, const Mapping& m) {
  return m.robust ? map_robust(u, m) : map_min_max(u, m);
}

// depth·(n^(1/g) − 1), the power skipped for n ≈ 0.
inline float gamma_depth(float n, float depth, float exponent) {
  const float h = detail::fast_pow(detail::max_value(n, 1e-30f), exponent);
  return depth * (detail::min_value(n > 1e-30f ? h : 0.0f, 1.0f) - 1.0f);
}

// z = depth·(n^(1/g) − 1) with n = map(u) on [begin, end) (eq. 3.8); g = 1 skips the power.
// One loop per mapping and power, so that each is free of branches and vectorises.
BASSO_VECTOR_CLONES
void depth_span(const float* __restrict u, std::size_t begin, std::size_t end,
                const Mapping& mapping, float depth, float exponent, bool apply_gamma,
                float* __restrict z) {
  const Mapping map = mapping;  // a local copy: z cannot alias it, so the loops vectorise
  if (map.robust && apply_gamma) {
    for (std::size_t i = begin; i < end; ++i)
      z[i] = gamma_depth(map_robust(u[i], map), depth, exponent);
  } else if (map.robust) {
    for (std::size_t i = begin; i < end; ++i) z[i] = depth * (map_robust(u[i], map) - 1.0f);
  } else if (apply_gamma) {
    for (std::size_t i = begin; i < end; ++i)
      z[i] = gamma_depth(map_min_max(u[i], map), depth, exponent);
  } else {
    for (std::size_t i = begin; i < end; ++i) z[i] = depth * (map_min_max(u[i], map) - 1.0f);
  }
}

// The values at fractions `tail` and 1 − `tail` of the part's sorted samples, from a 4096-bin
// histogram over [range.min, range.max] (linear inside a bin: within 1/4096 of the range).
Range tail_percentiles(const float* u, const std::uint8_t* mask, int rows, int cols, Range range,
                       double tail, int workers) {
  constexpr int bins = 4096;
  const float width = (range.max - range.min) / bins;
  // One histogram per row band, summed: counts, so the sum does not depend on the bands.
  std::vector<std::vector<std::uint32_t>> bands(static_cast<std::size_t>(workers));
  detail::parallel_rows(rows, workers, [&](int r0, int r1, int w) {
    std::vector<std::uint32_t>& count = bands[static_cast<std::size_t>(w)];
    count.assign(bins, 0);
    const std::size_t end = static_cast<std::size_t>(r1) * cols;
    for (std::size_t i = static_cast<std::size_t>(r0) * cols; i < end; ++i) {
      if (mask != nullptr && mask[i] == 0) continue;
      const int b = std::min(bins - 1, static_cast<int>((u[i] - range.min) / width));
      ++count[static_cast<std::size_t>(std::max(b, 0))];
    }
  });
  std::vector<std::uint32_t> count(bins, 0);
  std::size_t total = 0;
  for (const auto& band : bands)
    for (std::size_t b = 0; b < band.size(); ++b) count[b] += band[b], total += band[b];
  auto quantile = [&](double q) {
    const double target = q * static_cast<double>(total);
    double seen = 0;
    for (int b = 0; b < bins; ++b) {
      const double next = seen + count[static_cast<std::size_t>(b)];
      if (next >= target && count[static_cast<std::size_t>(b)] > 0)
        return range.min +
               width * static_cast<float>(b + (target - seen) / count[static_cast<std::size_t>(b)]);
      seen = next;
    }
    return range.max;
  };
  return {quantile(tail), quantile(1.0 - tail)};
}

Mapping make_mapping(const float* u, const std::uint8_t* mask, int rows, int cols, Range range,
                     const BasReliefOptions& o, int workers) {
  Mapping m;
  m.u_min = range.min;
  m.u_max = range.max;
  m.low = range.min;
  m.scale = 1.0f / (range.max - range.min);
  if (o.scaling != DepthScaling::robust) return m;
  const Range p = tail_percentiles(u, mask, rows, cols, range, o.tail_percent / 100.0, workers);
  if (!(p.max > p.min)) return m;  // (almost) all samples equal: min/max it is
  m.robust = true;
  m.low = p.min;
  m.scale = 1.0f / (p.max - p.min);
  m.tail_rate = static_cast<float>((1.0 - 2.0 * m.margin) / (m.margin * std::numbers::ln2));
  m.n_scale = 1.0f;
  m.n_lo = 0.0f;
  m.u_min = -std::numeric_limits<float>::infinity();  // unsnapped while measuring the ends
  m.u_max = std::numeric_limits<float>::infinity();
  const float lo = map_value(range.min, m), hi = map_value(range.max, m);
  m.u_min = range.min;
  m.u_max = range.max;
  m.n_lo = lo;
  m.n_scale = 1.0f / (hi - lo);
  return m;
}

// Step 6: z = depth·(n^(1/g) − 1), n = map(Ir) (eq. 3.8), background at −depth. Highest part
// sample → exactly 0, lowest → exactly −depth. A flat part → 0.
void normalise_to_depth(const float* u, const std::uint8_t* mask, int rows, int cols,
                        const BasReliefOptions& o, double gamma, int workers, float* z) {
  const Range range = part_range(u, mask, rows, cols, workers);
  const auto depth = static_cast<float>(o.depth_mm);
  const float span = range.max - range.min;
  const bool flat = !(span > 0.0f) || !std::isfinite(span);
  const Mapping map = flat ? Mapping{} : make_mapping(u, mask, rows, cols, range, o, workers);
  const auto exponent = static_cast<float>(1.0 / gamma);
  detail::parallel_rows(rows, workers, [&](int r0, int r1, int) {
    const std::size_t begin = static_cast<std::size_t>(r0) * cols;
    const std::size_t end = static_cast<std::size_t>(r1) * cols;
    if (flat)
      std::fill(z + begin, z + end, 0.0f);
    else
      depth_span(u, begin, end, map, depth, exponent, gamma != 1.0, z);
    if (mask != nullptr)
      for (std::size_t i = begin; i < end; ++i) z[i] = mask[i] != 0 ? z[i] : -depth;
  });
}

// z := closing of (s·z) by the ball, shifted so that the part's top is at 0; returns its span.
float close_scaled(const std::vector<float>& z0, float s, Heightfield& f, const BasReliefOptions& o,
                   int workers) {
  const std::uint8_t* mask = f.mask.empty() ? nullptr : f.mask.data();
  for (std::size_t i = 0; i < f.size(); ++i) f.heights[i] = s * z0[i];
  detail::close_by_ball(f.heights.data(), f.rows, f.cols, f.pitch_mm, o.tool_radius_mm, workers);
  const Range r = part_range(f.heights.data(), mask, f.rows, f.cols, workers);
  for (float& h : f.heights) h -= r.max;
  return r.max - r.min;
}

// Tool-aware: the relief becomes the closing by the ball of the relief stretched by s, with s
// chosen so that the closing spans the depth: span(s) = span(close(s·z)) grows with s, so s is
// found by doubling and bisection to 0.1 % (usually s ≈ 1.1–1.5 after 10–14 closings), then the
// result is stretched by the last ≤ 0.1 % and the background put at −depth. (Repeated
// close-and-stretch rounds stall on pictures whose forms are all narrower than the ball.)
void fit_to_tool(Heightfield& f, const BasReliefOptions& o, int workers) {
  const auto depth = static_cast<float>(o.depth_mm);
  const std::vector<float> z0 = f.heights;
  float lo = 1.0f, hi = 1.0f;
  float span = close_scaled(z0, hi, f, o, workers);
  if (!(span > 0.0f)) return;
  while (span < depth && hi < 1024.0f && !o.cancel.cancelled()) {
    lo = hi;
    hi *= 2.0f;
    span = close_scaled(z0, hi, f, o, workers);
  }
  for (int k = 0; k < 24 && !o.cancel.cancelled(); ++k) {
    if (span >= 0.999f * depth && span <= depth) break;
    const float mid = 0.5f * (lo + hi);
    span = close_scaled(z0, mid, f, o, workers);
    (span < depth ? lo : hi) = mid;
  }
  const std::uint8_t* mask = f.mask.empty() ? nullptr : f.mask.data();
  const float scale = span > 0.0f ? depth / span : 1.0f;
  for (std::size_t i = 0; i < f.size(); ++i)
    f.heights[i] = mask != nullptr && mask[i] == 0 ? -depth : f.heights[i] * scale;
}

// Edge-preserving pre-smoothing (smoothing.h): the full bilateral filter or its separable
// approximation, into `out`.
void pre_smooth(const GrayImage& image, const BasReliefOptions& o, int workers, float* out) {
  if (o.bilateral)
    detail::bilateral_filter(image.values.data(), image.rows, image.cols,
                             o.bilateral_sigma_space_px, o.bilateral_sigma_gray, workers, out);
  else
    detail::separable_bilateral_filter(image.values.data(), image.rows, image.cols,
                                       o.bilateral_sigma_space_px, o.bilateral_sigma_gray, workers,
                                       out);
}

}  // namespace

BasReliefOptions wang2011_options(ReliefMode mode) {
  BasReliefOptions o;
  o.mode = mode;
  o.alpha_ratio = 0.1;
  o.boost_weak_gradients = true;
  o.sigma_px = 2.0;
  o.lambda = 5.0;
  o.gamma = 2.5;
  o.scaling = DepthScaling::min_max;
  o.presmooth_sigma_px = 0.0;
  o.noise_floor_factor = 0.0;
  o.base_gain = 1.0;
  o.edge_presmooth = false;
  return o;
}

void release_relief_buffers() { detail::release_scratch_pool(); }

Result<BasReliefOptions> validate(BasReliefOptions options) {
  if (auto error = check(options)) return *error;
  return options;
}

Result<Heightfield> make_bas_relief(const GrayImage& image, const BasReliefOptions& options) {
  if (auto error = check(options)) return *error;
  if (auto error = check(image)) return *error;
  auto stopped = [] { return fail(ErrorCode::cancelled, "bas relief cancelled"); };
  if (options.cancel.cancelled()) return stopped();
  const int rows = image.rows, cols = image.cols;
  const std::size_t samples = image.values.size();
  const int workers = detail::worker_count(options.threads, rows, samples);
  const std::uint8_t* mask = image.mask.empty() ? nullptr : image.mask.data();

  // Pre-smoothing into scratch buffers (reused between reliefs, huge pages when fresh).
  std::optional<detail::Scratch> edge_smoothed, blurred;
  const float* values = image.values.data();
  if (options.bilateral || (options.edge_presmooth && options.mode == ReliefMode::gradient)) {
    edge_smoothed.emplace(samples);
    pre_smooth(image, options, workers, edge_smoothed->data());
    values = edge_smoothed->data();
    if (options.cancel.cancelled()) return stopped();
  }
  if (options.presmooth_sigma_px > 0.0 && options.mode == ReliefMode::gradient) {
    blurred.emplace(samples);
    // σ in picture pixels (the noise's own pitch), as grid samples.
    const double sigma = options.presmooth_sigma_px * std::max(1.0, options.picture_scale);
    detail::gaussian_blur(values, rows, cols, sigma, workers, blurred->data());
    values = blurred->data();
    edge_smoothed.reset();
    if (options.cancel.cancelled()) return stopped();
  }

  Heightfield field;
  field.rows = rows;
  field.cols = cols;
  field.pitch_mm = options.pitch_mm;
  field.mask = image.mask;
  field.heights.resize(samples);
  if (options.mode == ReliefMode::linear) {
    // ArtCAM-style baseline: height ∝ gray level (dark high when inverted), no gamma.
    std::vector<float> h(values, values + samples);
    if (options.invert)
      for (float& v : h) v = -v;
    BasReliefOptions plain = options;
    plain.scaling = DepthScaling::min_max;  // the baseline maps gray levels as they are
    normalise_to_depth(h.data(), mask, rows, cols, plain, 1.0, workers, field.heights.data());
  } else {
    // ν = k·σ_noise·√2: a forward difference of white noise σ has standard deviation σ√2.
    const double noise_floor =
        options.noise_floor_factor > 0.0 && options.mode == ReliefMode::gradient
            ? options.noise_floor_factor * std::numbers::sqrt2 *
                  detail::noise_sigma(values, mask, rows, cols)
            : 0.0;
    detail::Scratch relief(samples);
    if (!detail::gradient_domain_relief(values, mask, rows, cols, options, noise_floor, workers,
                                        relief.data()))
      return stopped();
    normalise_to_depth(relief.data(), mask, rows, cols, options, options.gamma, workers,
                       field.heights.data());
  }
  if (options.tool_radius_mm > 0.0) fit_to_tool(field, options, workers);
  if (options.cancel.cancelled()) return stopped();
  return field;
}

}  // namespace basso
