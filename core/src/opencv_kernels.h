#pragma once
// Private to basso_core: the few picture operations basso takes from OpenCV (the line drawings
// of picture and mesh sunken reliefs, thesis §5.3), built into a module of their own
// (core/src/opencv/, libbasso_opencv.so) and loaded on first use. OpenCV and what it pulls in
// (TBB, LAPACK, GLX, X11: about 10 ms of dynamic loading) then cost nothing to the commands that
// do not draw lines — `basso relief` of a photograph, `basso toolpath`, bassod's start.

#include <vector>

#include "basso/base/error.h"
#include "basso/core/gray_image.h"
#include "basso/core/line_drawing.h"
#include "basso/core/mesh_lines.h"

namespace basso::detail {

// The module's entry points. Their inputs are already validated by the callers in core.
struct OpenCvKernels {
  // line_drawing's strokes (options valid, picture non-empty): ink 0..1, 0 off the mask.
  GrayImage (*line_drawing)(const GrayImage& picture, const LineDrawingOptions& options);
  // stroke_outlines' loops.
  std::vector<std::vector<PixelPoint>> (*stroke_outlines)(const GrayImage& lines,
                                                          double tolerance_px);
  // Anti-aliased strokes `width_px` wide through the segments on a rows × cols raster, 0..1.
  GrayImage (*render_strokes)(const std::vector<MeshLineSegment>& segments, int rows, int cols,
                              double width_px);
};

// The symbol the module exports: a pointer to its table.
inline constexpr const char* kOpenCvKernelsSymbol = "basso_opencv_kernels";

// The kernels, loading the module the first time (thread-safe). The module is the one this build
// made, or the file named by the environment variable BASSO_OPENCV_MODULE. Error: unsupported,
// naming the module's path and the loader's message, when it cannot be loaded.
Result<const OpenCvKernels*> opencv_kernels();

}  // namespace basso::detail
