// Heightmap PNG + sidecar JSON (see heightmap_io.h for the file convention) and depth pictures.
#include "basso/core/heightmap_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>

#include <nlohmann/json.hpp>

#include "basso/base/parallel.h"
#include "basso/base/text_position.h"
#include "basso/core/png_file.h"
#include "image_decode.h"

namespace basso {
namespace {

constexpr double kLevels = 65535.0;

// Rows per worker for a parallel pass over a field `cols` wide: at least ~64 k samples each.
constexpr std::size_t rows_per_worker(int cols) {
  return std::max<std::size_t>(1, (std::size_t{1} << 16) / static_cast<std::size_t>(cols));
}
constexpr const char* kFormatName = "basso-heightmap";

struct Scale {
  double z_min = 0, z_max = 0;
};

std::unexpected<Error> field_error(ErrorCode code, std::string file, std::string field,
                                   std::string message) {
  Error e{code, std::move(message), std::move(file)};
  e.field = std::move(field);
  return std::unexpected(e);
}

Result<Scale> check_field(const Heightfield& f, const std::string& path) {
  if (f.rows < 1 || f.cols < 1 || f.size() != static_cast<std::size_t>(f.rows) * f.cols)
    return fail(ErrorCode::invalid_argument, "cannot save an empty or inconsistent heightfield",
                path);
  if (f.has_mask() && f.mask.size() != f.size())
    return fail(ErrorCode::invalid_argument, "mask size does not match the heightfield", path);
  if (!std::isfinite(f.pitch_mm) || f.pitch_mm <= 0)
    return field_error(ErrorCode::invalid_argument, path, "pitch_mm", "must be > 0");
  if (!std::isfinite(f.origin_x_mm) || !std::isfinite(f.origin_y_mm))
    return field_error(ErrorCode::invalid_argument, path, "origin", "must be finite");
  // Range and first non-finite sample per row band, merged in band order (min and max do not
  // depend on it; the first bad sample is the one with the smallest index).
  Scale s{INFINITY, -INFINITY};
  std::size_t bad = f.size();
  std::mutex merge;
  parallel_for(f.rows,
               [&](int r0, int r1, int) {
                 Scale band{INFINITY, -INFINITY};
                 std::size_t band_bad = f.size();
                 const std::size_t end = static_cast<std::size_t>(r1) * f.cols;
                 for (std::size_t i = static_cast<std::size_t>(r0) * f.cols; i < end; ++i) {
                   const float z = f.heights[i];
                   if (!std::isfinite(z)) {
                     band_bad = i;
                     break;
                   }
                   band.z_min = std::min<double>(band.z_min, z);
                   band.z_max = std::max<double>(band.z_max, z);
                 }
                 const std::scoped_lock lock(merge);
                 s.z_min = std::min(s.z_min, band.z_min);
                 s.z_max = std::max(s.z_max, band.z_max);
                 bad = std::min(bad, band_bad);
               },
               {.min_items_per_worker = rows_per_worker(f.cols)});
  if (bad < f.size())
    return fail(ErrorCode::invalid_argument,
                "height at row " + std::to_string(bad / f.cols) + ", column " +
                    std::to_string(bad % f.cols) + " is not finite",
                path);
  return s;
}

// Encoded samples for heights: the nearest of the 65536 levels between z_min and z_max (t + ½
// truncated is round-half-up, for t >= 0 the same as lround; no library call, so it vectorises).
struct Encoder {
  double z_min, levels_per_mm;
  explicit Encoder(const Scale& s)
      : z_min(s.z_min), levels_per_mm(s.z_max > s.z_min ? kLevels / (s.z_max - s.z_min) : 0.0) {}
  std::uint16_t operator()(float z) const {
    const double t = std::clamp((z - z_min) * levels_per_mm, 0.0, kLevels);
    // NOLINTNEXTLINE(bugprone-incorrect-roundings): t >= 0, where t + ½ truncated rounds
    return static_cast<std::uint16_t>(t + 0.5);
  }
};

// 16-bit gray, or RGBA with R = G = B = v and alpha from the mask; PNG top = field's highest row.
PngImage encode_png_pixels(const Heightfield& f, const Scale& s) {
  const bool mask = f.has_mask();
  PngImage m{f.cols, f.rows, mask ? 4 : 1, 16, {}};
  m.samples.resize(f.size() * m.channels);
  const Encoder encode(s);
  parallel_for(f.rows,
               [&](int r0, int r1, int) {
                 for (int r = r0; r < r1; ++r) {
                   std::uint16_t* row =
                       m.samples.data() +
                       static_cast<std::size_t>(f.rows - 1 - r) * f.cols * m.channels;
                   for (int c = 0; c < f.cols; ++c) {
                     const std::uint16_t v = encode(f.at(r, c));
                     if (!mask) {
                       row[c] = v;
                     } else {
                       row[4 * c] = row[4 * c + 1] = row[4 * c + 2] = v;
                       row[4 * c + 3] = f.inside(r, c) ? 65535 : 0;
                     }
                   }
                 }
               },
               {.min_items_per_worker = rows_per_worker(f.cols)});
  return m;
}

nlohmann::ordered_json sidecar_json(const Heightfield& f, const Scale& s) {
  nlohmann::ordered_json j;
  j["format"] = kFormatName;
  j["version"] = 1;
  j["rows"] = f.rows;
  j["cols"] = f.cols;
  j["pitch_mm"] = f.pitch_mm;
  j["origin_x_mm"] = f.origin_x_mm;
  j["origin_y_mm"] = f.origin_y_mm;
  j["z_min_mm"] = s.z_min;
  j["z_max_mm"] = s.z_max;
  j["mask"] = f.has_mask();
  j["encoding"] = "z = z_min_mm + v / 65535 * (z_max_mm - z_min_mm); PNG top row = highest y";
  return j;
}

struct Sidecar {
  int rows = 0, cols = 0;
  double pitch_mm = 0, origin_x_mm = 0, origin_y_mm = 0;
  Scale scale;
  bool mask = false;
};

constexpr double kMaxAbsHeightMm = 1e6;  // z_min_mm / z_max_mm bound, mm

Result<Sidecar> parse_sidecar(const std::string& path) {
  auto text = read_file_bytes(path, 1 << 20);
  if (!text) {
    Error e = text.error();
    if (e.code == ErrorCode::file_not_found)
      e.message =
          "no sidecar file: a heightmap PNG needs its scale in this JSON file "
          "(or load the picture as a depth image with a given depth)";
    return std::unexpected(e);
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(*text);
  } catch (const nlohmann::json::parse_error& e) {
    const TextPosition at = text_position(*text, e.byte);
    return fail(ErrorCode::parse_error, "not valid JSON", path, at.line, at.column);
  } catch (const nlohmann::json::out_of_range&) {  // e.g. 1e400 (found by fuzzing, issue 18)
    return fail(ErrorCode::parse_error, "a number out of the range of a double", path);
  }
  if (!j.is_object()) return fail(ErrorCode::invalid_spec, "expected a JSON object", path);
  auto number = [&](const char* key, double& out) -> Result<void> {
    if (!j.contains(key) || !j[key].is_number())
      return field_error(ErrorCode::invalid_spec, path, key, "missing or not a number");
    out = j[key].get<double>();
    if (!std::isfinite(out)) return field_error(ErrorCode::invalid_spec, path, key, "not finite");
    return {};
  };
  if (!j.contains("format") || j["format"] != kFormatName)
    return field_error(ErrorCode::invalid_spec, path, "format",
                       std::string("must be \"") + kFormatName + "\"");
  if (!j.contains("version") || j["version"] != 1)
    return field_error(ErrorCode::unsupported, path, "version", "only version 1 is known");
  Sidecar s;
  double rows = 0, cols = 0;
  for (auto [key, out] : {std::pair{"rows", &rows},
                          {"cols", &cols},
                          {"pitch_mm", &s.pitch_mm},
                          {"origin_x_mm", &s.origin_x_mm},
                          {"origin_y_mm", &s.origin_y_mm},
                          {"z_min_mm", &s.scale.z_min},
                          {"z_max_mm", &s.scale.z_max}})
    if (auto ok = number(key, *out); !ok) return std::unexpected(ok.error());
  if (rows < 1 || cols < 1 || rows != std::floor(rows) || cols != std::floor(cols) || rows > 1e6 ||
      cols > 1e6)
    return field_error(ErrorCode::invalid_spec, path, "rows",
                       "rows and cols must be whole numbers >= 1");
  s.rows = static_cast<int>(rows);
  s.cols = static_cast<int>(cols);
  if (s.pitch_mm <= 0) return field_error(ErrorCode::invalid_spec, path, "pitch_mm", "must be > 0");
  if (s.scale.z_max < s.scale.z_min)
    return field_error(ErrorCode::invalid_spec, path, "z_max_mm", "must be >= z_min_mm");
  // Heights are floats: a finite double such as 2.5e40 would load as -inf (found by fuzzing,
  // issue 18). A kilometre either way is far past any machine.
  for (auto [key, z] : {std::pair{"z_min_mm", s.scale.z_min}, {"z_max_mm", s.scale.z_max}})
    if (std::abs(z) > kMaxAbsHeightMm)
      return field_error(ErrorCode::invalid_spec, path, key,
                         "must be within ±1000000 mm (heights are stored as floats)");
  if (j.contains("mask")) {
    if (!j["mask"].is_boolean())
      return field_error(ErrorCode::invalid_spec, path, "mask", "must be true or false");
    s.mask = j["mask"].get<bool>();
  }
  return s;
}

void decode_samples(const detail::DecodedPicture& m, const Sidecar& s, Heightfield& f) {
  const double levels = m.full_scale;
  const double step = (s.scale.z_max - s.scale.z_min) / levels;
  const int channels = m.channels;
  const bool alpha = s.mask && (channels == 2 || channels == 4);
  if (alpha) f.mask.assign(f.size(), 0);
  for (int r = 0; r < f.rows; ++r) {
    for (int c = 0; c < f.cols; ++c) {
      f.at(r, c) = static_cast<float>(s.scale.z_min + m.at(f.rows - 1 - r, c, 0) * step);
      if (alpha)
        f.mask[f.index(r, c)] = m.at(f.rows - 1 - r, c, channels - 1) >= (levels + 1) / 2 ? 1 : 0;
    }
  }
}

}  // namespace

std::string heightmap_sidecar_path(const std::string& png_path) {
  return std::filesystem::path(png_path).replace_extension(".json").string();
}

Result<void> save_heightmap(const Heightfield& field, const std::string& png_path) {
  auto scale = check_field(field, png_path);
  if (!scale) return std::unexpected(scale.error());
  // Huffman-only deflate on every core: lossless like any level, within a few % of level 1's
  // size on a relief's noisy low bytes and several times faster (docs/performance.md).
  if (auto ok = write_png(encode_png_pixels(field, *scale), png_path, {.huffman_only = true});
      !ok) {
    Error e = ok.error();
    if (e.code == ErrorCode::io_error) e.message = "cannot write the heightmap PNG";
    return std::unexpected(e);
  }
  const std::string json_path = heightmap_sidecar_path(png_path);
  std::ofstream json(json_path, std::ios::trunc);
  if (!json || !(json << sidecar_json(field, *scale).dump(2) << "\n") || !json.flush())
    return fail(ErrorCode::io_error, "cannot write the heightmap sidecar JSON", json_path);
  return {};
}

Result<Heightfield> load_heightmap(const std::string& png_path,
                                   const ImageLoadOptions& image_options) {
  const std::string json_path = heightmap_sidecar_path(png_path);
  auto bytes = detail::read_image_file(png_path, image_options);
  if (!bytes) return std::unexpected(bytes.error());
  auto sidecar = parse_sidecar(json_path);
  if (!sidecar) return std::unexpected(sidecar.error());
  auto decoded = detail::decode_checked(std::as_bytes(std::span(*bytes)), png_path, image_options);
  if (!decoded) return std::unexpected(decoded.error());
  const detail::DecodedPicture& m = *decoded;
  if (m.height != sidecar->rows || m.width != sidecar->cols)
    return fail(ErrorCode::bad_format,
                "the picture is " + std::to_string(m.width) + " x " + std::to_string(m.height) +
                    " pixels but its sidecar says " + std::to_string(sidecar->cols) + " x " +
                    std::to_string(sidecar->rows),
                png_path);
  if (sidecar->mask && m.channels != 2 && m.channels != 4)
    return fail(ErrorCode::bad_format,
                "the sidecar says the heightmap has a mask but the PNG has no alpha channel",
                png_path);
  Heightfield f(sidecar->rows, sidecar->cols, sidecar->pitch_mm);
  f.origin_x_mm = sidecar->origin_x_mm;
  f.origin_y_mm = sidecar->origin_y_mm;
  if (m.full_scale != 65535.0f && m.full_scale != 255.0f)
    return fail(ErrorCode::unsupported, "heightmap samples must be 8- or 16-bit unsigned",
                png_path);
  decode_samples(m, *sidecar, f);
  return f;
}

Result<Heightfield> load_depth_image(const std::string& path, const DepthImageOptions& o) {
  if (!std::isfinite(o.depth_mm) || o.depth_mm <= 0)
    return field_error(ErrorCode::invalid_argument, path, "depth_mm",
                       "must be a finite number > 0 mm");
  if (!std::isfinite(o.pitch_mm) || o.pitch_mm <= 0)
    return field_error(ErrorCode::invalid_argument, path, "pitch_mm",
                       "must be a finite number > 0 mm");
  auto image = load_gray_image(path, o.image);
  if (!image) return std::unexpected(image.error());
  Heightfield f(image->rows, image->cols, o.pitch_mm);
  f.mask = std::move(image->mask);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double v = image->values[i];
    const bool background = !f.mask.empty() && f.mask[i] == 0;
    f.heights[i] = static_cast<float>(background ? -o.depth_mm
                                      : o.invert ? -v * o.depth_mm
                                                 : (v - 1.0) * o.depth_mm);
  }
  return f;
}

}  // namespace basso
