#pragma once
/// PNG files through libpng, written atomically (temporary name, fsync, rename).
#include <cstdint>
#include <string>
#include <vector>

namespace sh {

/// An 8-bit RGBA image, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  ///< width * height * 4 bytes
};

/// Encodes the image as PNG bytes. Throws std::runtime_error on a libpng failure.
std::string encode_png(const Image& img);

/// Writes the image to path atomically. Throws InputError naming the path on failure.
void write_png(const std::string& path, const Image& img);

/// Reads a PNG into RGBA. Throws InputError naming the path when it is not a readable PNG.
Image read_png(const std::string& path);

}  // namespace sh
