// TIFF through libtiff, read from memory. The size checked against the pixel limit is the one
// libtiff itself reads (issue 18: a header with two ImageWidth tags must not pass a check that
// reads a different one), and libtiff's own allocations are capped (TIFFOpenOptions).
#include <tiffio.h>

#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <string>

#include "image_decode.h"

namespace basso::detail {
namespace {

struct Memory {
  const std::byte* data;
  toff_t size, pos;
  std::string first_error;
};

tmsize_t read_proc(thandle_t h, void* out, tmsize_t n) {
  auto* m = static_cast<Memory*>(h);
  if (n < 0) return 0;
  const toff_t left = m->pos < m->size ? m->size - m->pos : 0;
  const toff_t count = std::min<toff_t>(left, static_cast<toff_t>(n));
  if (count == 0) return 0;  // (past the end: no pointer into the buffer is formed)
  std::memcpy(out, m->data + m->pos, count);
  m->pos += count;
  return static_cast<tmsize_t>(count);
}
tmsize_t write_proc(thandle_t, void*, tmsize_t) { return 0; }
toff_t seek_proc(thandle_t h, toff_t off, int whence) {
  auto* m = static_cast<Memory*>(h);
  const toff_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? m->pos : m->size;
  m->pos = base + off;
  return m->pos;
}
int close_proc(thandle_t) { return 0; }
toff_t size_proc(thandle_t h) { return static_cast<Memory*>(h)->size; }
int map_proc(thandle_t, void**, toff_t*) { return 0; }
void unmap_proc(thandle_t, void*, toff_t) {}

int on_error(TIFF*, void* user, const char*, const char* format, va_list args) {
  auto* m = static_cast<Memory*>(user);
  if (m->first_error.empty()) {
    char text[256];
    std::vsnprintf(text, sizeof text, format, args);
    m->first_error = text;
  }
  return 1;
}
int on_warning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

struct Fields {
  std::uint32_t width = 0, height = 0;
  std::uint16_t bits = 1, spp = 1, format = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG,
                photometric = PHOTOMETRIC_MINISBLACK, extra_count = 0;
};

Fields read_fields(TIFF* tif) {
  Fields f;
  TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &f.width);
  TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &f.height);
  TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &f.bits);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &f.spp);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &f.format);
  TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &f.planar);
  TIFFGetField(tif, TIFFTAG_PHOTOMETRIC, &f.photometric);
  std::uint16_t* types = nullptr;
  TIFFGetFieldDefaulted(tif, TIFFTAG_EXTRASAMPLES, &f.extra_count, &types);
  return f;
}

bool plain_layout(TIFF* tif, const Fields& f) {
  const bool kind = (f.format == SAMPLEFORMAT_UINT && (f.bits == 8 || f.bits == 16)) ||
                    (f.format == SAMPLEFORMAT_IEEEFP && f.bits == 32);
  const bool colour = f.photometric == PHOTOMETRIC_MINISBLACK ||
                      f.photometric == PHOTOMETRIC_MINISWHITE || f.photometric == PHOTOMETRIC_RGB;
  return kind && colour && f.spp <= 4 && f.planar == PLANARCONFIG_CONTIG && !TIFFIsTiled(tif);
}

// Strips of 8/16-bit integer or 32-bit float samples, interleaved, any compression.
Result<DecodedPicture> read_plain(TIFF* tif, const Fields& f, Memory& mem,
                                  const std::string& name) {
  DecodedPicture p;
  p.width = static_cast<int>(f.width);
  p.height = static_cast<int>(f.height);
  p.channels = f.spp;
  p.full_scale = f.format == SAMPLEFORMAT_IEEEFP ? 1.0f : f.bits == 16 ? 65535.0f : 255.0f;
  const std::size_t row_samples = static_cast<std::size_t>(f.width) * f.spp;
  p.samples.resize(row_samples * f.height);
  std::vector<unsigned char> line(static_cast<std::size_t>(TIFFScanlineSize(tif)));
  if (line.size() < row_samples * (f.bits / 8))
    return fail(ErrorCode::bad_format, "corrupt TIFF: bad scanline size", name);
  for (std::uint32_t r = 0; r < f.height; ++r) {
    if (TIFFReadScanline(tif, line.data(), r, 0) < 0)
      return fail(ErrorCode::bad_format, "corrupt TIFF data: " + mem.first_error, name);
    float* out = p.samples.data() + r * row_samples;
    for (std::size_t i = 0; i < row_samples; ++i) {
      if (f.bits == 8) {
        out[i] = line[i];
      } else if (f.bits == 16) {
        std::uint16_t v;
        std::memcpy(&v, line.data() + 2 * i, 2);  // libtiff gives host byte order
        out[i] = v;
      } else {
        std::memcpy(&out[i], line.data() + 4 * i, 4);
      }
    }
  }
  if (f.photometric == PHOTOMETRIC_MINISWHITE)
    for (std::size_t i = 0; i < p.samples.size(); i += f.spp)
      p.samples[i] = p.full_scale - p.samples[i];
  return p;
}

// Everything else libtiff can show (palette, tiles, planes, YCbCr, 1–4 bit): 8-bit RGBA.
Result<DecodedPicture> read_rgba(TIFF* tif, const Fields& f, Memory& mem, const std::string& name) {
  std::vector<std::uint32_t> rgba(static_cast<std::size_t>(f.width) * f.height);
  if (!TIFFReadRGBAImageOriented(tif, f.width, f.height, rgba.data(), ORIENTATION_TOPLEFT, 0))
    return fail(ErrorCode::bad_format, "corrupt or unsupported TIFF data: " + mem.first_error,
                name);
  DecodedPicture p;
  p.width = static_cast<int>(f.width);
  p.height = static_cast<int>(f.height);
  p.channels = f.extra_count > 0 ? 4 : 3;
  p.samples.resize(rgba.size() * p.channels);
  for (std::size_t i = 0; i < rgba.size(); ++i) {
    const std::uint32_t v = rgba[i];
    float* out = p.samples.data() + i * p.channels;
    out[0] = static_cast<float>(TIFFGetR(v));
    out[1] = static_cast<float>(TIFFGetG(v));
    out[2] = static_cast<float>(TIFFGetB(v));
    if (p.channels == 4) out[3] = static_cast<float>(TIFFGetA(v));
  }
  return p;
}

}  // namespace

Result<DecodedPicture> decode_tiff(std::span<const std::byte> bytes, const DecodeLimits& limits) {
  const std::string name(limits.name);
  Memory mem{bytes.data(), bytes.size(), 0, {}};
  TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
  TIFFOpenOptionsSetMaxSingleMemAlloc(options, static_cast<tmsize_t>(limits.max_alloc_bytes()));
  TIFFOpenOptionsSetErrorHandlerExtR(options, on_error, &mem);
  TIFFOpenOptionsSetWarningHandlerExtR(options, on_warning, &mem);
  TIFF* tif = TIFFClientOpenExt(name.c_str(), "rm", &mem, read_proc, write_proc, seek_proc,
                                close_proc, size_proc, map_proc, unmap_proc, options);
  TIFFOpenOptionsFree(options);
  if (tif == nullptr)
    return fail(ErrorCode::bad_format, "corrupt TIFF data: " + mem.first_error, name);
  struct Cleanup {
    TIFF* t;
    ~Cleanup() { TIFFClose(t); }
  } cleanup{tif};
  const Fields f = read_fields(tif);
  if (f.width == 0 || f.height == 0)
    return fail(ErrorCode::bad_format,
                "TIFF gives a size of " + std::to_string(f.width) + " x " +
                    std::to_string(f.height) + " pixels",
                name);
  // The size libtiff will decode, not the header probe's reading of it.
  if (auto ok = check_pixel_limit(limits.name, f.width, f.height, limits.max_megapixels); !ok)
    return std::unexpected(ok.error());
  if (f.spp > 4) return fail(ErrorCode::unsupported, std::to_string(f.spp) + " channels", name);
  return plain_layout(tif, f) ? read_plain(tif, f, mem, name) : read_rgba(tif, f, mem, name);
}

}  // namespace basso::detail
