// Box plots: a drawn image with the boxes where the numbers say, PNG round trip.
#include "steadyhand/render/boxplot.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace sh {
namespace {

// The box of values {lo, a, b, c, hi} with no outliers: quartiles a, b, c, whiskers lo, hi.
BoxStats box(double lo, double a, double b, double c, double hi) {
  BoxStats s;
  s.q1 = a, s.median = b, s.q3 = c, s.whisker_lo = lo, s.whisker_hi = hi, s.count = 5;
  return s;
}

// Counts pixels of the box fill colour in a column band.
int fill_pixels(const render::Image& im, int x0, int x1) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = &im.rgba[(static_cast<std::size_t>(y) * im.width + x) * 4];
      n += p[0] == 180 && p[1] == 205 && p[2] == 235;
    }
  return n;
}

TEST(BoxPlot, DrawsATallerBoxForTheWiderSpread) {
  const render::Image im = box_plot(
      "test", "value", {{"narrow", box(4.0, 4.5, 5.0, 5.5, 6.0), std::nullopt}, {"wide", box(1, 3, 5, 7, 9), 5.0}});
  ASSERT_EQ(im.width, 900);
  ASSERT_EQ(im.height, 520);
  // Plot area: x in [80, 870], two boxes centred at 1/4 and 3/4.
  const int narrow = fill_pixels(im, 80, 475), wide = fill_pixels(im, 475, 870);
  EXPECT_GT(narrow, 0);
  EXPECT_GT(wide, 3 * narrow);  // interquartile range 4 against 1
}

TEST(BoxPlot, PngRoundTrip) {
  const render::Image im = box_plot("t", "v", {{"a", box(1, 1.5, 2, 2.5, 3), std::nullopt}}, 200, 120);
  const auto path = std::filesystem::temp_directory_path() / ("sh_box_" + std::to_string(::getpid()) + ".png");
  render::write_png(path.string(), im);
  const render::Image back = render::read_png(path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(back.width, im.width);
  EXPECT_EQ(back.height, im.height);
  // The PNG is opaque RGB: compare the colour channels.
  for (std::size_t i = 0; i < im.rgba.size(); ++i) {
    if (i % 4 != 3) {
      ASSERT_EQ(back.rgba[i], im.rgba[i]) << i;
    }
  }
}

}  // namespace
}  // namespace sh
