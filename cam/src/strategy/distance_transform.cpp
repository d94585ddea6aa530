#include "strategy/distance_transform.h"

#include <cmath>
#include <limits>

namespace basso::cam::detail {
namespace {

// Squared distance standing for "no feature": far beyond any grid, small enough that adding q^2
// stays exact in double.
constexpr double kFar = 1e12;

// In place: d[i] = min over j of (i - j)^2 + f[j] (f given in d), n samples.
void envelope_1d(double* d, int n, std::vector<double>& f, std::vector<int>& v,
                 std::vector<double>& z) {
  f.assign(d, d + n);
  v.assign(static_cast<std::size_t>(n), 0);
  z.assign(static_cast<std::size_t>(n) + 1, 0.0);
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  const auto cross = [&](int q, int p) {
    return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
  };
  for (int q = 1; q < n; ++q) {
    double s = cross(q, v[k]);
    while (s <= z[k]) s = cross(q, v[--k]);  // terminates: z[0] = -infinity
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

std::vector<double> distance_transform(const std::vector<unsigned char>& feature, int rows,
                                       int cols) {
  std::vector<double> d(feature.size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = feature[i] ? 0.0 : kFar;
  std::vector<double> f, z, col(static_cast<std::size_t>(rows));
  std::vector<int> v;
  for (int r = 0; r < rows; ++r)
    envelope_1d(d.data() + static_cast<std::size_t>(r) * cols, cols, f, v, z);
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r) col[r] = d[static_cast<std::size_t>(r) * cols + c];
    envelope_1d(col.data(), rows, f, v, z);
    for (int r = 0; r < rows; ++r) d[static_cast<std::size_t>(r) * cols + c] = col[r];
  }
  for (double& x : d) x = x >= kFar / 2 ? 1e15 : std::sqrt(x);  // no feature anywhere: far
  return d;
}

}  // namespace basso::cam::detail
