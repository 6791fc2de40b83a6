#pragma once
/// RGBA8 images: PNG files (libpng), written atomically, and a tolerant comparison.
#include <cstdint>
#include <string>
#include <vector>

namespace sh::render {

/// 8-bit RGBA, rows top to bottom, 4 bytes a pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0) {}
  const std::uint8_t* pixel(int x, int y) const { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
};

/// Writes an RGB PNG (alpha dropped: frames are opaque) through a temporary file, fsync and rename,
/// so `path` appears whole or not at all. Throws InputError naming the path on failure.
void write_png(const std::string& path, const Image& img);

/// Reads a PNG (any bit depth / colour type) as RGBA8. Throws InputError naming the path.
Image read_png(const std::string& path);

/// How far two images are apart, channel by channel (alpha ignored).
struct ImageDiff {
  bool same_size = false;
  int max_channel_diff = 0;     ///< 0..255
  std::size_t pixels = 0;       ///< pixels compared
  std::size_t pixels_over = 0;  ///< pixels with a channel differing by more than the tolerance
  double mean_abs_diff = 0.0;   ///< over all RGB channels, 0..255
  /// pixels_over / pixels (1 when the sizes differ).
  double fraction_over() const noexcept;
};
ImageDiff compare_images(const Image& a, const Image& b, int tolerance);

/// A visual diff: |a − b| amplified ×4 over a darkened copy of a (for failure reports).
Image diff_image(const Image& a, const Image& b);

}  // namespace sh::render
