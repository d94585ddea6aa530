// make_bas_relief and validate (basso/core/bas_relief.h): input checks, the optional bilateral
// pre-smoothing, the linear baseline, and step 6 of Wang 2011 ch. 3 — normalise to [0, 1],
// gamma (eq. 3.8), scale to the depth, background at the base level.

#include "basso/core/bas_relief.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "dct_poisson.h"
#include "fast_math.h"
#include "gradient_relief.h"
#include "parallel_rows.h"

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
  };
  for (const Positive& p : positives)
    if (!std::isfinite(p.value) || !(p.value > 0.0) || p.value > p.max)
      return bad_option(p.field, p.value, p.range);
  if (!std::isfinite(o.lambda) || o.lambda < 0.0) return bad_option("lambda", o.lambda, ">= 0");
  if (o.threads < 0 || o.threads > 256) return bad_option("threads", o.threads, "in [0, 256]");
  if (o.mode != ReliefMode::gradient && o.mode != ReliefMode::linear && o.mode != ReliefMode::depth)
    return bad_option("mode", static_cast<double>(static_cast<int>(o.mode)), "gradient, linear or depth");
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
  const std::size_t samples = static_cast<std::size_t>(image.rows) * static_cast<std::size_t>(image.cols);
  if (image.values.size() != samples)
    return bad(text("image holds ", image.values.size(), " values for ", image.rows, " x ",
                    image.cols, " pixels"));
  if (!image.mask.empty() && image.mask.size() != samples)
    return bad(text("image mask holds ", image.mask.size(), " values for ", image.rows, " x ",
                    image.cols, " pixels"));
  if (!std::all_of(image.values.begin(), image.values.end(), [](float v) { return std::isfinite(v); }))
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
    ranges[static_cast<std::size_t>(w)] = span_range(
        u, mask, static_cast<std::size_t>(r0) * cols, static_cast<std::size_t>(r1) * cols);
  });
  Range all;
  for (const Range& r : ranges) all = {std::min(all.min, r.min), std::max(all.max, r.max)};
  return all;
}

// z = depth·(n^(1/g) − 1) with n = clamp((u − low)·scale, 0, 1) on [begin, end) (eq. 3.8);
// g = 1 skips the power.
BASSO_VECTOR_CLONES
void depth_span(const float* u, std::size_t begin, std::size_t end, float low, float scale,
                float depth, float exponent, bool apply_gamma, float* z) {
  using detail::clamp_value;
  if (apply_gamma) {
    for (std::size_t i = begin; i < end; ++i) {
      const float n = clamp_value((u[i] - low) * scale, 0.0f, 1.0f);
      const float h = detail::fast_pow(detail::max_value(n, 1e-30f), exponent);
      z[i] = depth * (detail::min_value(n > 1e-30f ? h : 0.0f, 1.0f) - 1.0f);
    }
  } else {
    for (std::size_t i = begin; i < end; ++i)
      z[i] = depth * (clamp_value((u[i] - low) * scale, 0.0f, 1.0f) - 1.0f);
  }
}

// Step 6: z = depth·(n^(1/g) − 1), n = (u − min)/(max − min) over the part (eq. 3.8), background
// at −depth. Highest part sample → exactly 0, lowest → exactly −depth. A flat part → 0.
void normalise_to_depth(const float* u, const std::uint8_t* mask, int rows, int cols,
                        double depth_mm, double gamma, int workers, float* z) {
  const Range range = part_range(u, mask, rows, cols, workers);
  const float depth = static_cast<float>(depth_mm);
  const float span = range.max - range.min;
  const bool flat = !(span > 0.0f) || !std::isfinite(span);
  const float scale = flat ? 0.0f : 1.0f / span;
  const float exponent = static_cast<float>(1.0 / gamma);
  detail::parallel_rows(rows, workers, [&](int r0, int r1, int) {
    const std::size_t begin = static_cast<std::size_t>(r0) * cols;
    const std::size_t end = static_cast<std::size_t>(r1) * cols;
    if (flat)
      std::fill(z + begin, z + end, 0.0f);
    else
      depth_span(u, begin, end, range.min, scale, depth, exponent, gamma != 1.0, z);
    if (mask != nullptr)
      for (std::size_t i = begin; i < end; ++i) z[i] = mask[i] != 0 ? z[i] : -depth;
  });
}

// Optional edge-preserving pre-smoothing (cv::bilateralFilter on a float copy), else the input.
std::vector<float> pre_smoothed(const GrayImage& image, const BasReliefOptions& o) {
  std::vector<float> out(image.values.size());
  const cv::Mat src(image.rows, image.cols, CV_32F, const_cast<float*>(image.values.data()));
  cv::Mat dst(image.rows, image.cols, CV_32F, out.data());
  cv::bilateralFilter(src, dst, -1, o.bilateral_sigma_gray, o.bilateral_sigma_space_px,
                      cv::BORDER_REFLECT_101);
  return out;
}

}  // namespace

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

  std::vector<float> smoothed;
  const float* values = image.values.data();
  if (options.bilateral) {
    smoothed = pre_smoothed(image, options);
    values = smoothed.data();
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
    normalise_to_depth(h.data(), mask, rows, cols, options.depth_mm, 1.0, workers,
                       field.heights.data());
    return field;
  }
  detail::Scratch relief(samples);
  if (!detail::gradient_domain_relief(values, mask, rows, cols, options, workers, relief.data()))
    return stopped();
  normalise_to_depth(relief.data(), mask, rows, cols, options.depth_mm, options.gamma, workers,
                     field.heights.data());
  return field;
}

}  // namespace basso
