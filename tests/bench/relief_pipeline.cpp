// Whole image → relief pipeline (after decode, before encode), basso's make_bas_relief with the
// thesis settings (wang2011_options) against a
// plain single-threaded OpenCV version of the same steps (forward differences, magnitude,
// attenuation with cv::pow, cv::GaussianBlur, divergence, cv::dct solve, normalise, gamma).
// Results: docs/performance.md. Run with
//   bench_relief_pipeline --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "basso/core/bas_relief.h"
#include "basso/core/poisson.h"

namespace {

// A photo-like test picture: smooth shading, a few hard edges and fine texture.
basso::GrayImage test_picture(int rows, int cols) {
  basso::GrayImage image(rows, cols);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> grain(-0.02f, 0.02f);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double x = double(c) / cols, y = double(r) / rows;
      double v = 0.5 + 0.3 * std::sin(6.0 * x) * std::cos(4.0 * y);
      if (std::hypot(x - 0.5, y - 0.5) < 0.2) v += 0.2;
      v += 0.05 * std::sin(80.0 * x + 50.0 * y);
      image.at(r, c) = static_cast<float>(std::clamp(v + grain(rng), 0.0, 1.0));
    }
  return image;
}

void set_sizes(benchmark::internal::Benchmark* b) {
  b->Args({512, 512})->Args({768, 1024})->Args({1024, 1024})->Args({2048, 2048});
  b->ArgNames({"rows", "cols"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

// threads: 0 = all cores. planning: how FFTW plans (basso::set_fft_planning).
void BM_basso_relief(benchmark::State& state, int threads, basso::FftPlanning planning) {
  basso::set_fft_planning(planning);
  const basso::GrayImage image = test_picture(int(state.range(0)), int(state.range(1)));
  basso::BasReliefOptions options = basso::wang2011_options();  // the steps the peer implements
  options.threads = threads;
  (void)basso::make_bas_relief(image, options);  // warm-up: FFTW plans are made once per size
  for (auto _ : state) {
    auto relief = basso::make_bas_relief(image, options);
    benchmark::DoNotOptimize(relief->heights.data());
  }
}
constexpr auto kEstimate = basso::FftPlanning::estimate;
constexpr auto kMeasure = basso::FftPlanning::measure;
BENCHMARK_CAPTURE(BM_basso_relief, all_cores_estimate, 0, kEstimate)->Apply(set_sizes);
BENCHMARK_CAPTURE(BM_basso_relief, all_cores_measure, 0, kMeasure)->Apply(set_sizes);
BENCHMARK_CAPTURE(BM_basso_relief, one_thread_measure, 1, kMeasure)->Apply(set_sizes);
// CPU time of the whole process (both workers), to show what the split costs in total.
BENCHMARK_CAPTURE(BM_basso_relief, all_cores_measure_process_cpu, 0, kMeasure)
    ->Apply(set_sizes)
    ->MeasureProcessCPUTime();

// The same steps, written plainly with OpenCV on one thread (the peer the issue names).
cv::Mat opencv_relief(const cv::Mat& image, const basso::BasReliefOptions& o) {
  const int rows = image.rows, cols = image.cols;
  // eq. 3.1–3.2: forward differences, 0 on the last column / row
  cv::Mat gx = cv::Mat::zeros(rows, cols, CV_32F), gy = cv::Mat::zeros(rows, cols, CV_32F);
  cv::subtract(image.colRange(1, cols), image.colRange(0, cols - 1), gx.colRange(0, cols - 1));
  cv::subtract(image.rowRange(1, rows), image.rowRange(0, rows - 1), gy.rowRange(0, rows - 1));
  // eq. 3.3–3.4: G' = G·(|G|/α)^(β−1), noise guard |G| < threshold → 0
  cv::Mat magnitude;
  cv::magnitude(gx, gy, magnitude);
  const double alpha = o.alpha_ratio * cv::mean(magnitude)[0];
  cv::Mat weak = magnitude < o.noise_threshold;
  cv::Mat factor;
  cv::max(magnitude, o.noise_threshold, magnitude);
  cv::pow(magnitude * (1.0 / alpha), o.beta - 1.0, factor);
  factor.setTo(0.0f, weak);
  gx = gx.mul(factor);
  gy = gy.mul(factor);
  // eq. 3.5–3.6: unsharp mask with a Gaussian of σ px
  const int ksize = 2 * int(std::ceil(3.0 * o.sigma_px)) + 1;
  cv::Mat blurred;
  cv::GaussianBlur(gx, blurred, {ksize, ksize}, o.sigma_px, o.sigma_px, cv::BORDER_REFLECT_101);
  cv::addWeighted(gx, 1.0 + o.lambda, blurred, -o.lambda, 0.0, gx);
  cv::GaussianBlur(gy, blurred, {ksize, ksize}, o.sigma_px, o.sigma_px, cv::BORDER_REFLECT_101);
  cv::addWeighted(gy, 1.0 + o.lambda, blurred, -o.lambda, 0.0, gy);
  gx.col(cols - 1).setTo(0.0f);
  gy.row(rows - 1).setTo(0.0f);
  // divergence (backward differences of the forward-difference field)
  cv::Mat div = gx + gy;
  cv::subtract(div.colRange(1, cols), gx.colRange(0, cols - 1), div.colRange(1, cols));
  cv::subtract(div.rowRange(1, rows), gy.rowRange(0, rows - 1), div.rowRange(1, rows));
  // eq. 3.7: orthonormal DCT-II, divide by the Neumann Laplacian's eigenvalues, inverse DCT
  cv::Mat spectrum;
  cv::dct(div, spectrum);
  cv::Mat eigen(rows, cols, CV_32F);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      eigen.at<float>(r, c) = float(2 * std::cos(std::numbers::pi * r / rows) +
                                    2 * std::cos(std::numbers::pi * c / cols) - 4);
  eigen.at<float>(0, 0) = 1.0f;
  cv::divide(spectrum, eigen, spectrum);
  spectrum.at<float>(0, 0) = 0.0f;
  cv::Mat relief;
  cv::dct(spectrum, relief, cv::DCT_INVERSE);
  // normalise, eq. 3.8, scale to [−depth, 0]
  cv::normalize(relief, relief, 0.0, 1.0, cv::NORM_MINMAX);
  cv::pow(relief, 1.0 / o.gamma, relief);
  relief = relief * o.depth_mm - o.depth_mm;
  return relief;
}

void BM_opencv_plain(benchmark::State& state) {
  cv::setNumThreads(1);
  basso::GrayImage image = test_picture(int(state.range(0)), int(state.range(1)));
  const cv::Mat mat(image.rows, image.cols, CV_32F, image.values.data());
  const basso::BasReliefOptions options = basso::wang2011_options();
  cv::Mat relief;
  for (auto _ : state) {
    relief = opencv_relief(mat, options);
    benchmark::DoNotOptimize(relief.data);
  }
  // Both compute the same relief: report the largest difference from basso's, in mm.
  const auto ours = basso::make_bas_relief(image, options);
  float worst = 0.0f;
  for (std::size_t i = 0; i < ours->heights.size(); ++i)
    worst = std::max(worst, std::abs(relief.ptr<float>()[i] - ours->heights[i]));
  state.counters["max_diff_mm"] = worst;
}
BENCHMARK(BM_opencv_plain)->Apply(set_sizes);

// The Poisson solve alone (DCT, eigenvalue division, inverse DCT), for the breakdown.
void BM_poisson_solve(benchmark::State& state, int threads, basso::FftPlanning planning) {
  basso::set_fft_planning(planning);
  const int rows = int(state.range(0)), cols = int(state.range(1));
  std::vector<float> div(std::size_t(rows) * cols);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  for (float& d : div) d = uniform(rng);
  (void)basso::solve_poisson_neumann(rows, cols, div, {.threads = threads});  // warm-up (plans)
  for (auto _ : state) {
    auto u = basso::solve_poisson_neumann(rows, cols, div, {.threads = threads});
    benchmark::DoNotOptimize(u->data());
  }
}
BENCHMARK_CAPTURE(BM_poisson_solve, all_cores_estimate, 0, kEstimate)->Apply(set_sizes);
BENCHMARK_CAPTURE(BM_poisson_solve, all_cores_measure, 0, kMeasure)->Apply(set_sizes);
BENCHMARK_CAPTURE(BM_poisson_solve, one_thread_measure, 1, kMeasure)->Apply(set_sizes);

}  // namespace

BENCHMARK_MAIN();
