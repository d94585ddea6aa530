#pragma once
// Private: steps 2–5 of the gradient-domain bas relief (Wang 2011 ch. 3) — gradients,
// silhouette removal, attenuation, unsharp masking, masking, divergence and the Poisson solve —
// fused into three passes over the image, split over worker threads by rows.

#include <cstdint>

#include "basso/core/bas_relief.h"
#include "dct_poisson.h"

namespace basso::detail {

// The unnormalised relief Ir (∇²Ir = div G'', Neumann boundaries, zero mean) of the height field
// `values` (rows × cols, row-major, the input after pre-smoothing). `mask` is null or rows × cols
// (0 = background). `noise_floor` is ν of the noise floor, gray levels per pixel (0 = none).
// `out` (rows × cols floats) receives Ir. Options must be valid. Returns false
// (out unusable) when options.cancel was cancelled: polled between passes and once per row.
bool gradient_domain_relief(const float* values, const std::uint8_t* mask, int rows, int cols,
                            const BasReliefOptions& options, double noise_floor, int workers,
                            float* out);

}  // namespace basso::detail
