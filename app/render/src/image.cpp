#include "steadyhand/render/image.hpp"

#include "steadyhand/base/atomic_file.hpp"
#include "steadyhand/base/errors.hpp"

#include <png.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>

namespace sh::render {

namespace {
void append_bytes(png_structp png, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
}
void no_flush(png_structp) {}
}  // namespace

void write_png(const std::string& path, const Image& img) {
  // Encoded in memory first, then written through AtomicFile: the file appears whole or not at all.
  std::string bytes;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) throw InputError(path + ": cannot initialise libpng");
  std::vector<std::uint8_t> row(static_cast<std::size_t>(img.width) * 3);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path + ": PNG encoding failed");
  }
  png_set_write_fn(png, &bytes, append_bytes, no_flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(img.width), static_cast<png_uint_32>(img.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Fast compression: frame sequences are written at video rates.
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  for (int y = 0; y < img.height; ++y) {
    const std::uint8_t* src = img.pixel(0, y);
    for (int x = 0; x < img.width; ++x) {
      row[3 * x] = src[4 * x];
      row[3 * x + 1] = src[4 * x + 1];
      row[3 * x + 2] = src[4 * x + 2];
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  AtomicFile f(path);
  f.write(bytes);
  f.commit();
}

Image read_png(const std::string& path) {
  png_image im{};
  im.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&im, path.c_str()))
    throw InputError(path + ": cannot read PNG (" + im.message + ")");
  im.format = PNG_FORMAT_RGBA;
  Image out(static_cast<int>(im.width), static_cast<int>(im.height));
  if (!png_image_finish_read(&im, nullptr, out.rgba.data(), 0, nullptr)) {
    png_image_free(&im);
    throw InputError(path + ": bad PNG (" + im.message + ")");
  }
  return out;
}

double ImageDiff::fraction_over() const noexcept {
  return same_size && pixels ? static_cast<double>(pixels_over) / static_cast<double>(pixels) : 1.0;
}

ImageDiff compare_images(const Image& a, const Image& b, int tolerance) {
  ImageDiff d;
  d.same_size = a.width == b.width && a.height == b.height && !a.rgba.empty();
  if (!d.same_size) return d;
  double sum = 0.0;
  const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
  d.pixels = n;
  for (std::size_t i = 0; i < n; ++i) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int diff = std::abs(int(a.rgba[4 * i + c]) - int(b.rgba[4 * i + c]));
      worst = std::max(worst, diff);
      sum += diff;
    }
    d.max_channel_diff = std::max(d.max_channel_diff, worst);
    if (worst > tolerance) ++d.pixels_over;
  }
  d.mean_abs_diff = sum / (3.0 * static_cast<double>(n));
  return d;
}

Image diff_image(const Image& a, const Image& b) {
  Image out(a.width, a.height);
  if (a.width != b.width || a.height != b.height) return out;
  for (std::size_t i = 0; i < out.rgba.size(); i += 4) {
    for (int c = 0; c < 3; ++c) {
      const int diff = std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c]));
      out.rgba[i + c] = static_cast<std::uint8_t>(std::min(255, a.rgba[i + c] / 4 + diff * 4));
    }
    out.rgba[i + 3] = 255;
  }
  return out;
}

}  // namespace sh::render
