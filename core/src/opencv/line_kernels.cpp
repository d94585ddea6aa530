// The OpenCV module's kernels (core/src/opencv_kernels.h): XDoG or Canny strokes and the §5.3.3
// clean-up of a picture, the strokes' outlines, and anti-aliased mesh strokes. Built as
// libbasso_opencv.so, the only code of basso that links OpenCV.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "../opencv_kernels.h"

namespace basso::detail {
namespace {

cv::Mat as_mat(const GrayImage& g) {
  return cv::Mat(g.rows, g.cols, CV_32F, const_cast<float*>(g.values.data()));  // read only
}

// Binary ink (255) from XDoG: D = G_σ I − τ G_kσ I < ε.
cv::Mat xdog(const cv::Mat& img, const LineDrawingOptions& o) {
  cv::Mat g1, g2;
  cv::GaussianBlur(img, g1, cv::Size(), o.sigma_px, o.sigma_px, cv::BORDER_REPLICATE);
  cv::GaussianBlur(img, g2, cv::Size(), o.k * o.sigma_px, o.k * o.sigma_px, cv::BORDER_REPLICATE);
  cv::Mat d = g1 - o.tau * g2, ink;
  // Soft edge −tanh(φ (D − ε)) >= 0.5  <=>  D <= ε − atanh(0.5)/φ.
  cv::compare(d, o.epsilon - std::atanh(0.5) / o.phi, ink, cv::CMP_LE);
  return ink;
}

cv::Mat canny(const cv::Mat& img, const LineDrawingOptions& o) {
  cv::Mat blurred, u8, edges;
  cv::GaussianBlur(img, blurred, cv::Size(), o.sigma_px, o.sigma_px, cv::BORDER_REPLICATE);
  blurred.convertTo(u8, CV_8U, 255.0);
  // Sobel 3x3 of a unit step is 4 per axis: a 0..255 step has L2 magnitude up to 4·√2·255.
  const double full = 4.0 * std::numbers::sqrt2 * 255.0;
  cv::Canny(u8, edges, o.canny_low * full, o.canny_high * full, 3, true);
  return edges;
}

void remove_small(cv::Mat& ink, int min_area) {
  if (min_area <= 0) return;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(ink, labels, stats, centroids, 8, CV_32S);
  std::vector<std::uint8_t> keep(static_cast<std::size_t>(n), 1);
  for (int i = 1; i < n; ++i)
    keep[static_cast<std::size_t>(i)] = stats.at<int>(i, cv::CC_STAT_AREA) >= min_area;
  for (int r = 0; r < ink.rows; ++r)
    for (int c = 0; c < ink.cols; ++c)
      if (!keep[static_cast<std::size_t>(labels.at<int>(r, c))]) ink.at<std::uint8_t>(r, c) = 0;
}

GrayImage line_drawing(const GrayImage& picture, const LineDrawingOptions& o) {
  const cv::Mat img = as_mat(picture);
  cv::Mat ink = o.detector == LineDetector::xdog ? xdog(img, o) : canny(img, o);
  if (!picture.mask.empty()) {
    // Strokes only on the figure; its silhouette is a line too (the occluding contour).
    cv::Mat m(picture.rows, picture.cols, CV_8U, const_cast<std::uint8_t*>(picture.mask.data())),
        edge;
    cv::Mat m255 = m * 255, eroded;
    cv::erode(m255, eroded, cv::Mat());
    cv::subtract(m255, eroded, edge);
    cv::bitwise_or(ink, edge, ink);
    cv::bitwise_and(ink, m255, ink);
  }
  if (o.stroke_width_px > 1) {
    const int w = o.stroke_width_px;
    cv::dilate(ink, ink, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(w, w)));
  }
  for (int i = 0; i < o.open_passes; ++i) {
    cv::erode(ink, ink,
              cv::getStructuringElement(cv::MORPH_RECT, cv::Size(o.erode_px, o.erode_px)));
    cv::dilate(ink, ink,
               cv::getStructuringElement(cv::MORPH_RECT, cv::Size(o.dilate_px, o.dilate_px)));
  }
  remove_small(ink, o.min_area_px);
  cv::Mat soft;
  ink.convertTo(soft, CV_32F, 1.0 / 255.0);
  if (o.antialias_sigma_px > 0)
    cv::GaussianBlur(soft, soft, cv::Size(), o.antialias_sigma_px, o.antialias_sigma_px,
                     cv::BORDER_REPLICATE);
  GrayImage out(picture.rows, picture.cols);
  out.mask = picture.mask;
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) out.at(r, c) = std::clamp(soft.at<float>(r, c), 0.0f, 1.0f);
  if (!out.mask.empty())
    for (std::size_t i = 0; i < out.size(); ++i)
      if (!out.mask[i]) out.values[i] = 0.0f;
  return out;
}

std::vector<std::vector<PixelPoint>> stroke_outlines(const GrayImage& lines, double tolerance_px) {
  cv::Mat ink(lines.rows + 2, lines.cols + 2, CV_8U, cv::Scalar(0));  // a ring so contours close
  for (int r = 0; r < lines.rows; ++r)
    for (int c = 0; c < lines.cols; ++c)
      ink.at<std::uint8_t>(r + 1, c + 1) = lines.at(r, c) >= 0.5f ? 255 : 0;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(ink, contours, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  std::vector<std::vector<PixelPoint>> out;
  for (const auto& contour : contours) {
    std::vector<cv::Point> simple;
    cv::approxPolyDP(contour, simple, std::max(tolerance_px, 0.0), true);
    if (simple.size() < 3 || std::abs(cv::contourArea(simple)) < 0.5) continue;
    std::vector<PixelPoint> loop;
    loop.reserve(simple.size());
    for (const auto& p : simple) loop.push_back({p.x - 1.0, p.y - 1.0});
    out.push_back(std::move(loop));
  }
  return out;
}

GrayImage render_strokes(const std::vector<MeshLineSegment>& segments, int rows, int cols,
                         double width_px) {
  cv::Mat ink(rows, cols, CV_8U, cv::Scalar(0));
  const int thickness = std::max(1, static_cast<int>(std::lround(width_px)));
  constexpr int kShift = 4;  // sub-pixel end points, 1/16 pixel
  auto fixed = [](const PixelPoint& p) {
    return cv::Point(static_cast<int>(std::lround(p.x * 16)),
                     static_cast<int>(std::lround(p.y * 16)));
  };
  for (const MeshLineSegment& s : segments)
    cv::line(ink, fixed(s.a), fixed(s.b), cv::Scalar(255), thickness, cv::LINE_AA, kShift);
  GrayImage lines(rows, cols, 0.0f);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) lines.at(r, c) = ink.at<std::uint8_t>(r, c) / 255.0f;
  return lines;
}

constexpr OpenCvKernels kKernels{line_drawing, stroke_outlines, render_strokes};

}  // namespace
}  // namespace basso::detail

// The module's one export (found by name with dlsym).
extern "C" __attribute__((visibility("default"))) const basso::detail::OpenCvKernels*
basso_opencv_kernels() {
  return &basso::detail::kKernels;
}
