#include "strategy/pass_check.h"

#include <algorithm>
#include <cmath>

namespace basso::cam::detail {

bool LineCl::proves_clear(const Point3& a, const Point3& b) const {
  const int n = static_cast<int>(cl.size());
  if (n < 2 || a.y != y_mm || b.y != y_mm) return false;
  const Point3& l = a.x <= b.x ? a : b;
  const Point3& r = a.x <= b.x ? b : a;
  const auto x_at = [&](int k) { return origin_x_mm + (first + k) * pitch_mm; };
  if (!(l.x >= x_at(0) && r.x <= x_at(n - 1))) return false;  // NaN too: nothing proven
  // The intervals [x_k, x_k+1], k in [k0, k1], cover [l.x, r.x] (checked, not assumed: the
  // division rounds).
  int k0 = std::clamp(static_cast<int>(std::floor((l.x - x_at(0)) / pitch_mm)), 0, n - 2);
  int k1 = std::clamp(static_cast<int>(std::floor((r.x - x_at(0)) / pitch_mm)), 0, n - 2);
  while (k0 > 0 && x_at(k0) > l.x) --k0;
  while (k1 < n - 2 && x_at(k1 + 1) < r.x) ++k1;
  if (x_at(k0) > l.x || x_at(k1 + 1) < r.x) return false;
  const double dx = r.x - l.x;
  const auto z_at = [&](double x) {  // the move's height at x (its lower end when vertical)
    if (!(dx > 0)) return std::min(l.z, r.z);
    return l.z + (r.z - l.z) * ((x - l.x) / dx);
  };
  for (int k = k0; k <= k1; ++k) {
    const double lo = std::max(l.x, x_at(k)), hi = std::min(r.x, x_at(k + 1));
    if (lo > hi) continue;
    const double z = std::min(z_at(lo), z_at(hi));
    if (!(z >= std::max<double>(cl[k], cl[k + 1]))) return false;  // NaN: not proven
  }
  return true;
}

}  // namespace basso::cam::detail
