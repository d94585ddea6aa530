#include "basso/core/relief_from_picture.h"

#include <cmath>
#include <optional>
#include <utility>

namespace basso {

Result<Heightfield> relief_from_picture(const GrayImage& picture, const GridRequest& grid_request,
                                        BasReliefOptions options, const ReliefStageDone& done,
                                        const ReliefMaker& make) {
  auto grid = grid_for_picture(picture.rows, picture.cols, grid_request);
  if (!grid) return std::unexpected(grid.error());
  options.pitch_mm = grid->pitch_mm;
  // Samples per picture pixel (geometric mean of the two axes): the pre-smoothing's unit.
  options.picture_scale = std::sqrt(static_cast<double>(grid->rows) * grid->cols /
                                    (static_cast<double>(picture.rows) * picture.cols));
  auto valid = validate(std::move(options));
  if (!valid) return std::unexpected(valid.error());
  // A picture already at the grid's size is used as it is (no copy: one picture-sized buffer
  // less to fault in).
  std::optional<GrayImage> resampled;
  if (grid->rows != picture.rows || grid->cols != picture.cols) {
    auto samples = resample(picture, grid->rows, grid->cols);
    if (!samples) return std::unexpected(samples.error());
    resampled = std::move(*samples);
  }
  const GrayImage& samples = resampled ? *resampled : picture;
  if (done) done("resampled");
  auto relief = make ? make(samples, *valid) : make_bas_relief(samples, *valid);
  if (relief && done) done("relief");
  return relief;
}

}  // namespace basso
