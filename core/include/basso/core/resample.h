#pragma once
// Resampling a picture to the sample grid of the relief it becomes: the user asks for a width (or
// height) in mm and a pixel pitch in mm; the picture is resampled to that many samples before any
// relief algorithm runs (issue 2, step 7): area interpolation where it shrinks, cubic where it
// grows.
//
// Grid convention (matches Heightfield::width_mm()): a relief of width W mm has
// cols = round(W / pitch) + 1 samples, the first at x = 0 and the last at x = W, so the carved
// part is exactly W wide. The pitch is then adjusted to W / (cols - 1) (within half a sample of
// the request) and the other side follows the picture's aspect ratio (rows / cols of pixels).

#include "basso/base/error.h"
#include "basso/core/gray_image.h"

namespace basso {

struct SampleGrid {
  int rows = 0;
  int cols = 0;
  double pitch_mm = 0.1;  // exact pitch of the grid, mm
  double width_mm() const { return (cols - 1) * pitch_mm; }
  double height_mm() const { return (rows - 1) * pitch_mm; }
};

struct GridRequest {
  double width_mm = 0.0;   // wanted width (x extent), mm; 0 = follow height_mm. Range >= 0
  double height_mm = 0.0;  // wanted height (y extent), mm; used only when width_mm == 0. >= 0
  double pitch_mm = 0.1;   // wanted distance between samples, mm. Default 0.1, range > 0
  // Largest grid accepted, in millions of samples (keeps a 1 m relief at 0.001 mm from eating
  // the memory). Default 64, range > 0.
  double max_megasamples = 64.0;
};

// The grid for a picture of image_rows x image_cols pixels. Exactly one of width_mm / height_mm
// must be > 0. Errors: invalid_argument (field named) for NaN, negative or zero sizes,
// too_large over max_megasamples.
Result<SampleGrid> grid_for_picture(int image_rows, int image_cols, const GridRequest& request);

// `image` resampled to rows x cols, each axis on its own: values with area interpolation where
// the axis shrinks (each output sample averages the source area it covers) and Keys cubic
// convolution (a = -1/2, borders replicated, clamped to [0, 1]) where it grows — evenly spaced
// samples, no cross-hatch when the gradient method amplifies them. The mask (if any) with
// nearest neighbour so it stays 0/1.
// Same size → an exact copy. Errors: invalid_argument for sizes < 1 or an empty image.
Result<GrayImage> resample(const GrayImage& image, int rows, int cols);

}  // namespace basso
