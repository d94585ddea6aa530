// Generates the JPEG fixtures of the tests (no JPEG encoder is hand-written in the tests):
//  - gradient_east.jpg (image_io_test): colour, 64 x 32: gray level 4 * column (left dark, right
//    bright) in the top half, pure red (255, 0, 0) in the bottom half, quality 95.
//  - ramp_q10.jpg (deblock_test): gray, 64 x 64, the smooth ramp 60 + 0.6 x + 0.3 y, quality 10
//    (its 8 x 8 blocks show as steps).
// Build and run: g++ -std=c++20 make_jpeg_fixture.cpp $(pkg-config --cflags --libs opencv4) &&
// ./a.out
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

int main() {
  cv::Mat m(32, 64, CV_8UC3);
  for (int r = 0; r < 32; ++r)
    for (int c = 0; c < 64; ++c) {
      const auto g = static_cast<unsigned char>(4 * c);
      m.at<cv::Vec3b>(r, c) = r < 16 ? cv::Vec3b(g, g, g) : cv::Vec3b(0, 0, 255);  // B, G, R
    }
  if (!cv::imwrite("gradient_east.jpg", m, {cv::IMWRITE_JPEG_QUALITY, 95})) return 1;
  cv::Mat ramp(64, 64, CV_8UC1);
  for (int r = 0; r < 64; ++r)
    for (int c = 0; c < 64; ++c)
      ramp.at<unsigned char>(r, c) = cv::saturate_cast<unsigned char>(60 + 0.6 * c + 0.3 * r);
  return cv::imwrite("ramp_q10.jpg", ramp, {cv::IMWRITE_JPEG_QUALITY, 10}) ? 0 : 1;
}
