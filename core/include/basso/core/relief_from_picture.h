#pragma once
// The one picture → relief recipe both front ends use (`basso relief`, and bassod's relief
// stage through pipeline/): the sample grid for the picture's aspect and the wanted size, the
// options checked at that grid's pitch, the picture resampled onto the grid, then the bas relief
// (make_bas_relief, Wang 2011 ch. 3).

#include <functional>
#include <string_view>

#include "basso/base/error.h"
#include "basso/core/bas_relief.h"
#include "basso/core/gray_image.h"
#include "basso/core/heightfield.h"
#include "basso/core/resample.h"

namespace basso {

// Called once each step is done: "resampled" (the picture is on the grid), "relief".
using ReliefStageDone = std::function<void(std::string_view step)>;

// The relief made from the picture once it is on the grid, with the checked options (pitch set).
// Default make_bas_relief; the sunken-relief kinds of `basso relief` pass their own.
using ReliefMaker =
    std::function<Result<Heightfield>(const GrayImage& samples, const BasReliefOptions& options)>;

// The relief of `picture` on the grid `grid` asks for, with `options` (its pitch_mm is replaced
// by the grid's). Errors, before any work is done where they can be: grid_for_picture's
// (invalid_argument naming the size field, too_large), validate's (invalid_argument naming the
// option), then resample's and the maker's (make_bas_relief: cancelled when options.cancel is).
Result<Heightfield> relief_from_picture(const GrayImage& picture, const GridRequest& grid,
                                        BasReliefOptions options, const ReliefStageDone& done = {},
                                        const ReliefMaker& make = {});

}  // namespace basso
