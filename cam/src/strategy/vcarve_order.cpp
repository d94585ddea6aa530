#include "vcarve_order.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace basso::cam::detail {
namespace {

struct End {
  std::size_t section;
  bool at_end;  // the section's last point (enter it reversed)
  double x, y;
};

class EndGrid {
 public:
  EndGrid(const std::vector<End>& ends) : ends_(ends) {
    double lx = 1e300, ly = 1e300, hx = -1e300, hy = -1e300;
    for (const auto& e : ends)
      lx = std::min(lx, e.x), ly = std::min(ly, e.y), hx = std::max(hx, e.x),
      hy = std::max(hy, e.y);
    const double side = std::max({hx - lx, hy - ly, 1e-9});
    n_ = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(ends.size()) / 2)), 1, 2048);
    x0_ = lx, y0_ = ly, cell_ = side / n_ * (1 + 1e-9);
    cells_.resize(static_cast<std::size_t>(n_) * n_);
    for (std::size_t i = 0; i < ends.size(); ++i) cells_[cell(ends[i].x, ends[i].y)].push_back(i);
  }
  // The nearest end of an unused section to (x, y); npos when every section is used.
  std::size_t nearest(double x, double y, const std::vector<bool>& used) {
    const int cx = std::clamp(static_cast<int>((x - x0_) / cell_), 0, n_ - 1);
    const int cy = std::clamp(static_cast<int>((y - y0_) / cell_), 0, n_ - 1);
    double best = std::numeric_limits<double>::infinity();
    std::size_t found = npos;
    for (int ring = 0; ring <= n_; ++ring) {
      // Every end in ring k is at least (k - 1) cells away from (x, y).
      if (found != npos && (ring - 1) * cell_ > best) break;
      for (int j = cy - ring; j <= cy + ring; ++j)
        for (int i = cx - ring; i <= cx + ring; ++i) {
          if (i < 0 || j < 0 || i >= n_ || j >= n_) continue;
          if (std::max(std::abs(i - cx), std::abs(j - cy)) != ring) continue;
          auto& bucket = cells_[static_cast<std::size_t>(j) * n_ + i];
          std::erase_if(bucket, [&](std::size_t k) { return used[ends_[k].section]; });
          for (std::size_t k : bucket) {
            const double d = std::hypot(ends_[k].x - x, ends_[k].y - y);
            if (d < best) best = d, found = k;
          }
        }
    }
    return found;
  }
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

 private:
  std::size_t cell(double x, double y) const {
    const int i = std::clamp(static_cast<int>((x - x0_) / cell_), 0, n_ - 1);
    const int j = std::clamp(static_cast<int>((y - y0_) / cell_), 0, n_ - 1);
    return static_cast<std::size_t>(j) * n_ + i;
  }
  const std::vector<End>& ends_;
  int n_ = 1;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  std::vector<std::vector<std::size_t>> cells_;
};

}  // namespace

void order_sections_by_grid(std::vector<Section>& sections, const Point3& start) {
  std::vector<End> ends;
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const auto& p = sections[i].points;
    if (p.empty()) continue;
    ends.push_back({i, false, p.front().x, p.front().y});
    if (sections[i].reversible && !sections[i].closed)
      ends.push_back({i, true, p.back().x, p.back().y});
  }
  if (ends.empty()) return;
  EndGrid grid(ends);
  std::vector<bool> used(sections.size(), false);
  std::vector<Section> out;
  out.reserve(sections.size());
  double x = start.x, y = start.y;
  for (std::size_t k = grid.nearest(x, y, used); k != EndGrid::npos; k = grid.nearest(x, y, used)) {
    Section s = std::move(sections[ends[k].section]);
    used[ends[k].section] = true;
    if (ends[k].at_end) std::reverse(s.points.begin(), s.points.end());
    x = s.points.back().x, y = s.points.back().y;
    out.push_back(std::move(s));
  }
  sections = std::move(out);
}

}  // namespace basso::cam::detail
