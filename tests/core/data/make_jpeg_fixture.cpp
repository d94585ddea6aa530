// Generates gradient_east.jpg, the JPEG fixture of image_io_test (no JPEG encoder is hand-written
// in the tests). Colour picture, 64 x 32: gray level 4 * column (left dark, right bright) in the
// top half, pure red (255, 0, 0) in the bottom half, quality 95.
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
  return cv::imwrite("gradient_east.jpg", m, {cv::IMWRITE_JPEG_QUALITY, 95}) ? 0 : 1;
}
