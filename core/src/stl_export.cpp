// Binary STL writer for heightfield solids (see stl_export.h). Binary STL: 80-byte header,
// uint32 triangle count, then per triangle normal + 3 vertices as little-endian float32 and a
// uint16 attribute word (50 bytes).
#include "basso/core/stl_export.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <vector>

namespace basso {
namespace {

static_assert(std::endian::native == std::endian::little,
              "binary STL writer assumes little-endian");

struct Vec3 {
  float x, y, z;
};

Vec3 unit_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  const float ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const float vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  Vec3 n{uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx};
  const float len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
  if (len > 0) n = {n.x / len, n.y / len, n.z / len};
  return n;
}

// Buffers whole triangles (a fixed block of kTriangles records, filled in place) and writes them
// in large blocks; remembers the first failure.
class TriangleWriter {
 public:
  explicit TriangleWriter(std::FILE* file) : file_(file), buffer_(kTriangles * kRecord) {}
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = unit_normal(a, b, c);
    const std::array<float, 12> v{n.x, n.y, n.z, a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z};
    char* at = buffer_.data() + used_ * kRecord;
    std::memcpy(at, v.data(), 48);
    at[48] = at[49] = 0;
    ++count_;
    if (++used_ == kTriangles) flush();
  }
  void flush() {
    const std::size_t bytes = used_ * kRecord;
    if (ok_ && bytes > 0) ok_ = std::fwrite(buffer_.data(), 1, bytes, file_) == bytes;
    used_ = 0;
  }
  bool ok() const { return ok_; }
  std::uint64_t count() const { return count_; }

 private:
  static constexpr std::size_t kRecord = 50;                      // bytes per triangle
  static constexpr std::size_t kTriangles = (1 << 20) / kRecord;  // ~1 MiB blocks
  std::FILE* file_;
  std::vector<char> buffer_;
  std::size_t used_ = 0;  // triangles in buffer_
  std::uint64_t count_ = 0;
  bool ok_ = true;
};

Result<void> check(const Heightfield& f, const StlOptions& o, const std::string& path) {
  auto bad = [&](const char* field, std::string message) {
    Error e{ErrorCode::invalid_argument, std::move(message), path};
    e.field = field;
    return std::unexpected(e);
  };
  if (f.rows < 2 || f.cols < 2 || f.size() != static_cast<std::size_t>(f.rows) * f.cols)
    return bad("heightfield", "an STL solid needs at least 2 x 2 samples (got " +
                                  std::to_string(f.cols) + " x " + std::to_string(f.rows) + ")");
  if (!std::isfinite(f.pitch_mm) || f.pitch_mm <= 0) return bad("pitch_mm", "must be > 0");
  if (!std::isfinite(f.origin_x_mm) || !std::isfinite(f.origin_y_mm))
    return bad("origin", "must be finite");
  if (!std::isfinite(o.base_thickness_mm) || o.base_thickness_mm <= 0 ||
      o.base_thickness_mm > 10000)
    return bad("base_thickness_mm", "must be a number in (0, 10000] mm (got " +
                                        std::to_string(o.base_thickness_mm) + ")");
  if (std::ranges::any_of(f.heights, [](float z) { return !std::isfinite(z); }))
    return bad("heights", "the heightfield holds a non-finite height");
  if (stl_triangle_count(f.rows, f.cols) > std::numeric_limits<std::uint32_t>::max())
    return bad("heightfield", "too many samples for one binary STL (over 2^32 triangles)");
  return {};
}

// Surface, walls and base; the boundary is walked counter-clockwise seen from above (+z), so the
// outside is on the right of each segment a → b.
void write_solid(const Heightfield& f, float base_z, TriangleWriter& out) {
  std::vector<float> xs(f.cols), ys(f.rows);
  for (int c = 0; c < f.cols; ++c) xs[c] = static_cast<float>(f.x_mm(c));
  for (int r = 0; r < f.rows; ++r) ys[r] = static_cast<float>(f.y_mm(r));
  for (int r = 0; r + 1 < f.rows; ++r) {
    const float* lo = f.heights.data() + f.index(r, 0);
    const float* hi = f.heights.data() + f.index(r + 1, 0);
    for (int c = 0; c + 1 < f.cols; ++c) {
      const Vec3 p00{xs[c], ys[r], lo[c]}, p10{xs[c + 1], ys[r], lo[c + 1]};
      const Vec3 p01{xs[c], ys[r + 1], hi[c]}, p11{xs[c + 1], ys[r + 1], hi[c + 1]};
      out.triangle(p00, p10, p11);
      out.triangle(p00, p11, p01);
    }
  }
  const Vec3 centre{(xs.front() + xs.back()) / 2, (ys.front() + ys.back()) / 2, base_z};
  auto segment = [&](int ra, int ca, int rb, int cb) {
    const Vec3 a_top{xs[ca], ys[ra], f.at(ra, ca)}, b_top{xs[cb], ys[rb], f.at(rb, cb)};
    const Vec3 a_bot{xs[ca], ys[ra], base_z}, b_bot{xs[cb], ys[rb], base_z};
    out.triangle(a_bot, b_bot, b_top);
    out.triangle(a_bot, b_top, a_top);
    out.triangle(centre, b_bot, a_bot);
  };
  const int last_r = f.rows - 1, last_c = f.cols - 1;
  for (int c = 0; c < last_c; ++c) segment(0, c, 0, c + 1);            // front, +x
  for (int r = 0; r < last_r; ++r) segment(r, last_c, r + 1, last_c);  // right, +y
  for (int c = last_c; c > 0; --c) segment(last_r, c, last_r, c - 1);  // back, -x
  for (int r = last_r; r > 0; --r) segment(r, 0, r - 1, 0);            // left, -y
}

}  // namespace

std::uint64_t stl_triangle_count(int rows, int cols) {
  if (rows < 2 || cols < 2) return 0;
  const std::uint64_t r = rows - 1, c = cols - 1;
  return 2 * r * c + 6 * r + 6 * c;
}

Result<StlSummary> write_stl(const Heightfield& field, const std::string& path,
                             const StlOptions& options) {
  if (auto ok = check(field, options, path); !ok) return std::unexpected(ok.error());
  const auto [lo, hi] = std::ranges::minmax(field.heights);
  const auto base_z = static_cast<float>(lo - options.base_thickness_mm);

  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file)
    return fail(ErrorCode::io_error,
                std::string("cannot create the STL file: ") + std::strerror(errno), path);
  std::array<char, 80> header{};
  std::string text = options.header;
  if (text.starts_with("solid")) text = "basso " + text;
  std::memcpy(header.data(), text.data(), std::min<std::size_t>(text.size(), header.size()));
  const auto count = static_cast<std::uint32_t>(stl_triangle_count(field.rows, field.cols));
  bool ok = std::fwrite(header.data(), 1, header.size(), file) == header.size() &&
            std::fwrite(&count, sizeof count, 1, file) == 1;
  TriangleWriter writer(file);
  if (ok) {
    write_solid(field, base_z, writer);
    writer.flush();
    ok = writer.ok() && writer.count() == count;
  }
  ok = (std::fclose(file) == 0) && ok;
  if (!ok) {
    std::error_code ec;
    std::filesystem::remove(path, ec);
    return fail(ErrorCode::io_error, "writing the STL file failed (disk full?)", path);
  }
  StlSummary s;
  s.triangles = count;
  s.min_x_mm = field.x_mm(0);
  s.max_x_mm = field.x_mm(field.cols - 1);
  s.min_y_mm = field.y_mm(0);
  s.max_y_mm = field.y_mm(field.rows - 1);
  s.min_z_mm = base_z;
  s.max_z_mm = hi;
  return s;
}

}  // namespace basso
