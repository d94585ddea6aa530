#pragma once
// Private: exact Euclidean distance transform on a grid (Felzenszwalb & Huttenlocher 2012,
// "Distance Transforms of Sampled Functions", the 1-D lower-envelope algorithm applied to rows
// then columns).

#include <vector>

namespace basso::cam::detail {

// Distance (in samples) from each sample to the nearest sample with feature[i] != 0;
// a large value (1e15) everywhere when there is no feature. rows * cols, row-major.
std::vector<double> distance_transform(const std::vector<unsigned char>& feature, int rows,
                                       int cols);

}  // namespace basso::cam::detail
