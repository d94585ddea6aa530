// Reliefs from real photographs (issue 12): per photo, the fine-detail energy of the default
// gradient relief against `--mode linear` at equal depth, the JPEG quality-40 noise figure, the
// carved depth of the dry run with a 1 mm ball (default relief and tool-aware relief), and the
// relief's time. Photos: Debian's opencv-doc and python3-skimage (scripts/deps.sh installs both);
// photos that are absent are skipped with a message. Metrics (docs/relief.md, "Measured on
// photographs"):
//   detail  = std of (n − G₄ ∗ n) over the central 80 % × 80 %, n = the relief scaled to [0, 1] by
//             its own range, G₄ a Gaussian of σ = 4 samples;
//   noise   = RMS of (relief from the q40 JPEG − relief from the picture) over the same region,
//             as % of the used depth;
//   carved  = (max − min of the dry run's carved stock over the relief) / depth, in %.
// Run: bench_relief_photos --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//      bench_relief_photos --sweep [SETTING...]   (the option sweep that chose the defaults;
//                                                    see parse_setting)
//      bench_relief_photos --write-1024 DIR   (writes DIR/photo1024.{png,jpg} for the CLI timing)
//      bench_relief_photos --jpeg 30   (JPEG deblocking: blockiness and relief error, off / on)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
// jpeglib.h needs FILE and size_t declared first.
#include <jpeglib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "basso/cam/simulate/dry_run.h"
#include "basso/cam/strategy/raster.h"
#include "basso/core/bas_relief.h"
#include "basso/core/image_io.h"
#include "basso/core/png_file.h"
#include "basso/core/resample.h"

namespace {

using namespace basso;

struct Photo {
  const char* kind;
  const char* path;
};

const Photo kPhotos[] = {
    {"portrait", "/usr/lib/python3/dist-packages/skimage/data/astronaut.png"},
    {"portrait_bw", "/usr/lib/python3/dist-packages/skimage/data/camera.png"},
    {"animal_fur", "/usr/share/doc/opencv-doc/examples/data/baboon.jpg"},
    {"animal_cat", "/usr/lib/python3/dist-packages/skimage/data/chelsea.png"},
    {"coins", "/usr/lib/python3/dist-packages/skimage/data/coins.png"},
    {"printed_page", "/usr/lib/python3/dist-packages/skimage/data/page.png"},
    {"building", "/usr/share/doc/opencv-doc/examples/data/building.jpg"},
    {"still_life", "/usr/share/doc/opencv-doc/examples/data/fruits.jpg"},
};

constexpr double kWidthMm = 100.0, kPitchMm = 0.1, kDepthMm = 2.5;

// The picture's luminance as 8-bit samples (top row first) and its JPEG at `quality`.
std::string gray_jpeg(const GrayImage& g, int quality) {
  std::vector<unsigned char> pixels(g.size());
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c)
      pixels[static_cast<std::size_t>(g.rows - 1 - r) * g.cols + c] =
          static_cast<unsigned char>(std::lround(std::clamp(g.at(r, c), 0.0f, 1.0f) * 255.0f));
  jpeg_compress_struct cinfo{};
  jpeg_error_mgr err{};
  cinfo.err = jpeg_std_error(&err);
  jpeg_create_compress(&cinfo);
  unsigned char* out = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&cinfo, &out, &size);
  cinfo.image_width = static_cast<JDIMENSION>(g.cols);
  cinfo.image_height = static_cast<JDIMENSION>(g.rows);
  cinfo.input_components = 1;
  cinfo.in_color_space = JCS_GRAYSCALE;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, quality, TRUE);
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW row = pixels.data() + static_cast<std::size_t>(cinfo.next_scanline) * g.cols;
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  std::string bytes(reinterpret_cast<const char*>(out), size);
  jpeg_destroy_compress(&cinfo);
  std::free(out);
  return bytes;
}

// The 8-bit luminance itself (what the JPEG compresses), so the q40 difference is compression only.
GrayImage quantised(const GrayImage& g) {
  GrayImage q = g;
  for (float& v : q.values) v = std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f) / 255.0f;
  return q;
}

GrayImage on_grid(const GrayImage& picture) {
  GridRequest request;
  request.width_mm = kWidthMm;
  request.pitch_mm = kPitchMm;
  const SampleGrid grid = *grid_for_picture(picture.rows, picture.cols, request);
  return *resample(picture, grid.rows, grid.cols);
}

std::vector<float> blurred(const std::vector<float>& v, int rows, int cols, double sigma) {
  const int radius = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> w(static_cast<std::size_t>(2 * radius + 1));
  double total = 0;
  for (int k = -radius; k <= radius; ++k)
    total += w[k + radius] = std::exp(-0.5 * k * k / (sigma * sigma));
  for (double& x : w) x /= total;
  auto clamp_index = [](int i, int n) { return std::clamp(i, 0, n - 1); };
  std::vector<float> tmp(v.size()), out(v.size());
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      double s = 0;
      for (int k = -radius; k <= radius; ++k)
        s += w[k + radius] * v[static_cast<std::size_t>(r) * cols + clamp_index(c + k, cols)];
      tmp[static_cast<std::size_t>(r) * cols + c] = static_cast<float>(s);
    }
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      double s = 0;
      for (int k = -radius; k <= radius; ++k)
        s += w[k + radius] * tmp[static_cast<std::size_t>(clamp_index(r + k, rows)) * cols + c];
      out[static_cast<std::size_t>(r) * cols + c] = static_cast<float>(s);
    }
  return out;
}

bool central(int r, int c, int rows, int cols) {
  return r >= rows / 10 && r < rows - rows / 10 && c >= cols / 10 && c < cols - cols / 10;
}

double detail_energy(const Heightfield& h) {
  const auto [lo, hi] = std::minmax_element(h.heights.begin(), h.heights.end());
  std::vector<float> n(h.size());
  for (std::size_t i = 0; i < n.size(); ++i) n[i] = (h.heights[i] - *lo) / (*hi - *lo);
  const std::vector<float> smooth = blurred(n, h.rows, h.cols, 4.0);
  double sum = 0, sum_sq = 0;
  long count = 0;
  for (int r = 0; r < h.rows; ++r)
    for (int c = 0; c < h.cols; ++c)
      if (central(r, c, h.rows, h.cols)) {
        const double d = n[h.index(r, c)] - smooth[h.index(r, c)];
        sum += d, sum_sq += d * d, ++count;
      }
  const double mean = sum / count;
  return std::sqrt(std::max(0.0, sum_sq / count - mean * mean));
}

double noise_percent(const Heightfield& clean, const Heightfield& noisy) {
  double sum_sq = 0;
  long count = 0;
  for (int r = 0; r < clean.rows; ++r)
    for (int c = 0; c < clean.cols; ++c)
      if (central(r, c, clean.rows, clean.cols)) {
        const double d = noisy.at(r, c) - clean.at(r, c);
        sum_sq += d * d, ++count;
      }
  const HeightRange range = height_range(clean);
  return 100.0 * std::sqrt(sum_sq / count) / (range.max - range.min);
}

// Carved span of a ball raster finish (X passes, stepover 0.2 mm) over the relief, % of depth.
double carved_percent(const Heightfield& relief, double ball_diameter_mm) {
  cam::Tool ball;
  ball.name = "ball";
  ball.kind = cam::ToolKind::ball;
  ball.diameter_mm = ball_diameter_mm;
  cam::RasterOptions raster;
  raster.stepover_mm = 0.2;
  auto op = cam::raster_finish(relief, ball, raster);
  if (!op) return -1;
  cam::Toolpath toolpath;
  toolpath.operations.push_back(std::move(*op));
  cam::DryRunOptions dry;  // the stock takes the relief's grid
  dry.stock.thickness_mm = 20.0;
  auto run = cam::dry_run(toolpath, ball, dry, &relief);
  if (!run) return -1;
  const HeightRange carved = height_range(run->stock);
  const HeightRange wanted = height_range(relief);
  return 100.0 * (carved.max - carved.min) / (wanted.max - wanted.min);
}

}  // namespace

namespace {

struct Measured {
  double detail_gradient = 0, detail_linear = 0, noise_gradient = 0, noise_linear = 0;
  double carved_default = 0, carved_tool = 0;
};

struct Inputs {
  GrayImage clean, jpeg;  // on the relief grid
  double scale = 1;       // relief samples per picture pixel
};

std::optional<Inputs> load_photo(const Photo& photo) {
  if (!std::filesystem::exists(photo.path)) return std::nullopt;
  auto picture = load_gray_image(photo.path);
  if (!picture) return std::nullopt;
  const GrayImage eight = quantised(*picture);
  const std::string q40 = gray_jpeg(eight, 40);
  auto decoded = decode_gray_image(std::as_bytes(std::span(q40)), "q40.jpg");
  if (!decoded) return std::nullopt;
  Inputs in{on_grid(eight), on_grid(*decoded)};
  in.scale = std::sqrt(static_cast<double>(in.clean.rows) * in.clean.cols /
                       (static_cast<double>(picture->rows) * picture->cols));
  return in;
}

BasReliefOptions with_depth(BasReliefOptions o) {
  o.depth_mm = kDepthMm;
  o.pitch_mm = kPitchMm;
  return o;
}

Measured measure(const Inputs& in, const BasReliefOptions& gradient, bool carve) {
  BasReliefOptions linear = with_depth({});
  linear.mode = ReliefMode::linear;
  BasReliefOptions g = with_depth(gradient);
  g.picture_scale = in.scale;  // as relief_from_picture sets it
  const Heightfield hg = *make_bas_relief(in.clean, g), hl = *make_bas_relief(in.clean, linear);
  Measured m;
  m.detail_gradient = detail_energy(hg);
  m.detail_linear = detail_energy(hl);
  m.noise_gradient = noise_percent(hg, *make_bas_relief(in.jpeg, g));
  m.noise_linear = noise_percent(hl, *make_bas_relief(in.jpeg, linear));
  if (carve) {
    m.carved_default = carved_percent(hg, 1.0);
    BasReliefOptions aware = g;
    aware.tool_radius_mm = 0.5;
    m.carved_tool = carved_percent(*make_bas_relief(in.clean, aware), 1.0);
  }
  return m;
}

void BM_photo(benchmark::State& state, const Photo& photo, const Inputs& in) {
  BasReliefOptions options = with_depth({});
  options.picture_scale = in.scale;
  for (auto _ : state) {
    auto relief = make_bas_relief(in.clean, options);
    benchmark::DoNotOptimize(relief->heights.data());
  }
  // The figures are computed once per photo (the dry runs take seconds), the timing per run.
  static std::map<std::string, Measured> cache;
  if (!cache.contains(photo.kind)) cache[photo.kind] = measure(in, {}, true);
  const Measured& m = cache[photo.kind];
  state.counters["detail_ratio"] = m.detail_gradient / m.detail_linear;
  state.counters["noise_pct"] = m.noise_gradient;
  state.counters["noise_linear_pct"] = m.noise_linear;
  state.counters["noise_ratio"] = m.noise_gradient / m.noise_linear;
  state.counters["carved_pct_default"] = m.carved_default;
  state.counters["carved_pct_tool"] = m.carved_tool;
  state.SetLabel(std::string(photo.kind) + " " + std::to_string(in.clean.cols) + "x" +
                 std::to_string(in.clean.rows));
}

void BM_photo_tool_aware(benchmark::State& state, const Inputs& in) {
  BasReliefOptions options = with_depth({});
  options.picture_scale = in.scale;
  options.tool_radius_mm = 0.5;
  for (auto _ : state) {
    auto relief = make_bas_relief(in.clean, options);
    benchmark::DoNotOptimize(relief->heights.data());
  }
}

// One setting of the sweep: "thesis" or "default", then comma-separated key=value changes, e.g.
// "default,lambda=3,sigma=4" (keys: lambda sigma presmooth floor alpha beta gamma tail boost
// minmax robust bilateral bspace bgray keep base).
BasReliefOptions parse_setting(const std::string& text) {
  BasReliefOptions o = text.starts_with("thesis") ? wang2011_options() : BasReliefOptions{};
  std::size_t pos = text.find(',');
  while (pos != std::string::npos) {
    const std::size_t next = text.find(',', pos + 1);
    const std::string item =
        text.substr(pos + 1, next == std::string::npos ? std::string::npos : next - pos - 1);
    const std::size_t eq = item.find('=');
    const std::string key = item.substr(0, eq);
    const double v = eq == std::string::npos ? 1.0 : std::stod(item.substr(eq + 1));
    if (key == "lambda")
      o.lambda = v;
    else if (key == "sigma")
      o.sigma_px = v;
    else if (key == "presmooth")
      o.presmooth_sigma_px = v;
    else if (key == "floor")
      o.noise_floor_factor = v;
    else if (key == "alpha")
      o.alpha_ratio = v;
    else if (key == "beta")
      o.beta = v;
    else if (key == "gamma")
      o.gamma = v;
    else if (key == "tail")
      o.tail_percent = v;
    else if (key == "boost")
      o.boost_weak_gradients = v != 0;
    else if (key == "minmax")
      o.scaling = v != 0 ? DepthScaling::min_max : DepthScaling::robust;
    else if (key == "robust")
      o.scaling = v != 0 ? DepthScaling::robust : DepthScaling::min_max;
    else if (key == "keep")
      o.base_gain = v;
    else if (key == "base")
      o.base_sigma_px = v;
    else if (key == "bilateral")
      o.bilateral = v != 0;
    else if (key == "edge")
      o.edge_presmooth = v != 0;
    else if (key == "bspace")
      o.bilateral_sigma_space_px = v;
    else if (key == "bgray")
      o.bilateral_sigma_gray = v;
    else
      std::fprintf(stderr, "unknown sweep key %s\n", key.c_str());
    pos = next;
  }
  return o;
}

// The option sweep behind the defaults: one line per setting, per photo detail ratio / noise
// ratio, then the worst photo's.
void sweep(const std::vector<std::pair<Photo, Inputs>>& photos,
           const std::vector<std::string>& settings) {
  for (const auto& [photo, in] : photos) std::printf("%s ", photo.kind);
  std::printf("\n");
  for (const std::string& name : settings) {
    const BasReliefOptions setting = parse_setting(name);
    std::printf("%-44s", name.c_str());
    double worst_detail = 1e9, worst_noise = 0;
    for (const auto& [photo, in] : photos) {
      const BasReliefOptions& o = setting;
      const Measured m = measure(in, o, false);
      const double d = m.detail_gradient / m.detail_linear, n = m.noise_gradient / m.noise_linear;
      worst_detail = std::min(worst_detail, d);
      worst_noise = std::max(worst_noise, n);
      std::printf(" %5.2f/%4.2f", d, n);
    }
    std::printf(" | %5.2f %5.2f\n", worst_detail, worst_noise);
    std::fflush(stdout);
  }
}

// Ratio of the mean |step| across 8-pixel block boundaries to the mean |step| elsewhere, along
// rows and columns of a picture on its own grid (1 = no blocks show).
double blockiness(const GrayImage& g) {
  double at = 0, off = 0;
  long n_at = 0, n_off = 0;
  for (int r = 0; r + 1 < g.rows; ++r)
    for (int c = 0; c + 1 < g.cols; ++c) {
      const double dx = std::fabs(g.at(r, c + 1) - g.at(r, c));
      const double dy = std::fabs(g.at(r + 1, c) - g.at(r, c));
      ((c + 1) % 8 == 0 ? at : off) += dx;
      ++((c + 1) % 8 == 0 ? n_at : n_off);
      // Rows are flipped by the decoder: the file's row boundaries are at g.rows − 8k.
      ((g.rows - 1 - r) % 8 == 0 ? at : off) += dy;
      ++((g.rows - 1 - r) % 8 == 0 ? n_at : n_off);
    }
  return (at / n_at) / (off / n_off);
}

// JPEG deblocking on real photographs (--jpeg QUALITY): per photo, the blockiness of the decoded
// JPEG without and with deblocking, and the default gradient relief's JPEG error (as the noise
// figure: RMS difference from the relief of the 8-bit picture, % of the depth) without and with.
int jpeg_report(int quality) {
  std::printf("quality %d: photo, blockiness raw / deblocked, relief error %% raw / deblocked\n",
              quality);
  for (const Photo& p : kPhotos) {
    auto picture = load_gray_image(p.path);
    if (!picture) continue;
    const GrayImage eight = quantised(*picture);
    const std::string jpeg = gray_jpeg(eight, quality);
    ImageLoadOptions raw_options;
    raw_options.jpeg_deblock = false;
    auto raw = decode_gray_image(std::as_bytes(std::span(jpeg)), "raw.jpg", raw_options);
    auto smooth = decode_gray_image(std::as_bytes(std::span(jpeg)), "deblocked.jpg");
    if (!raw || !smooth) return 1;
    BasReliefOptions o = with_depth({});
    const GrayImage grid = on_grid(eight);
    o.picture_scale = std::sqrt(static_cast<double>(grid.rows) * grid.cols /
                                (static_cast<double>(eight.rows) * eight.cols));
    const Heightfield clean = *make_bas_relief(grid, o);
    const double e_raw = noise_percent(clean, *make_bas_relief(on_grid(*raw), o));
    const double e_smooth = noise_percent(clean, *make_bas_relief(on_grid(*smooth), o));
    std::printf("%-13s %5.2f / %5.2f   %5.2f / %5.2f\n", p.kind, blockiness(*raw),
                blockiness(*smooth), e_raw, e_smooth);
  }
  return 0;
}

// A real photograph at 1024 × 1024 for the whole-process CLI timing: the astronaut portrait
// (512²) enlarged by the cubic resampler, as colour-free 8-bit PNG and JPEG (q90).
int write_1024(const std::string& dir) {
  auto picture = load_gray_image(kPhotos[0].path);
  if (!picture) {
    std::fprintf(stderr, "cannot read %s: %s\n", kPhotos[0].path,
                 picture.error().to_string().c_str());
    return 1;
  }
  const GrayImage big = quantised(*resample(*picture, 1024, 1024));
  PngImage png{1024, 1024, 1, 8, std::vector<std::uint16_t>(big.size())};
  for (int r = 0; r < 1024; ++r)
    for (int c = 0; c < 1024; ++c)
      png.samples[static_cast<std::size_t>(1023 - r) * 1024 + c] =
          static_cast<std::uint16_t>(std::lround(big.at(r, c) * 255));
  std::filesystem::create_directories(dir);
  if (!write_png(png, dir + "/photo1024.png")) return 1;
  const std::string jpeg = gray_jpeg(big, 90);
  std::FILE* f = std::fopen((dir + "/photo1024.jpg").c_str(), "wb");
  if (f == nullptr) return 1;
  std::fwrite(jpeg.data(), 1, jpeg.size(), f);
  std::fclose(f);
  std::printf("wrote %s/photo1024.png and %s/photo1024.jpg\n", dir.c_str(), dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--write-1024") return write_1024(argv[2]);
  if (argc == 3 && std::string(argv[1]) == "--jpeg") return jpeg_report(std::stoi(argv[2]));
  static std::vector<std::pair<Photo, Inputs>> photos;
  // BASSO_SWEEP_PHOTOS=kind,kind… limits the photos (to explore settings on a few).
  const char* only = std::getenv("BASSO_SWEEP_PHOTOS");
  const std::string wanted = only != nullptr ? "," + std::string(only) + "," : "";
  for (const Photo& p : kPhotos) {
    if (only != nullptr && wanted.find("," + std::string(p.kind) + ",") == std::string::npos)
      continue;
    if (auto in = load_photo(p)) {
      photos.emplace_back(p, std::move(*in));
    } else {
      std::fprintf(stderr,
                   "bench_relief_photos: skipping %s (%s not found: scripts/deps.sh installs "
                   "opencv-doc and python3-skimage)\n",
                   p.kind, p.path);
    }
  }
  if (argc >= 2 && std::string(argv[1]) == "--sweep") {
    std::vector<std::string> settings(argv + 2, argv + argc);
    if (settings.empty())
      settings = {"thesis", "thesis,robust", "thesis,robust,gamma=1", "default"};
    sweep(photos, settings);
    return 0;
  }
  for (const auto& [photo, in] : photos) {
    benchmark::RegisterBenchmark((std::string("BM_photo/") + photo.kind).c_str(), BM_photo, photo,
                                 in)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(5);
    benchmark::RegisterBenchmark((std::string("BM_photo_tool_aware/") + photo.kind).c_str(),
                                 BM_photo_tool_aware, in)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
