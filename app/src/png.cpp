#include "steadyhand/app/png.hpp"

#include "steadyhand/engine/atomic_file.hpp"
#include "steadyhand/engine/errors.hpp"

#include <png.h>

#include <cstdio>
#include <memory>
#include <stdexcept>

namespace sh {

namespace {
void append_to_string(png_structp png, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
}
void no_flush(png_structp) {}
}  // namespace

std::string encode_png(const Image& img) {
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng: cannot create a write structure");
  }
  // libpng reports errors by longjmp; nothing with a destructor is live between here and the end.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng: encoding failed");
  }
  png_set_write_fn(png, &out, append_to_string, no_flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(img.width), static_cast<png_uint_32>(img.height), 8,
               PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < img.height; ++y)
    png_write_row(png, const_cast<png_bytep>(img.rgba.data() + static_cast<std::size_t>(y) * img.width * 4));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

void write_png(const std::string& path, const Image& img) {
  std::string bytes;
  try {
    bytes = encode_png(img);
  } catch (const std::runtime_error& e) {
    throw InputError(path + ": " + e.what());
  }
  AtomicFile f(path);
  f.write(bytes);
  f.commit();
}

Image read_png(const std::string& path) {
  png_image im{};
  im.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&im, path.c_str()))
    throw InputError(path + ": not a readable PNG (" + im.message + ")");
  im.format = PNG_FORMAT_RGBA;
  Image out;
  out.width = static_cast<int>(im.width);
  out.height = static_cast<int>(im.height);
  out.rgba.resize(PNG_IMAGE_SIZE(im));
  if (!png_image_finish_read(&im, nullptr, out.rgba.data(), 0, nullptr)) {
    png_image_free(&im);
    throw InputError(path + ": cannot decode the PNG (" + std::string(im.message) + ")");
  }
  return out;
}

}  // namespace sh
