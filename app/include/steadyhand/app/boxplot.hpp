#pragma once
/// Box plots like the paper's figures 5 and 6, drawn with SDL2's software renderer and SDL2_ttf
/// (no display needed) into an RGBA image.
#include "steadyhand/app/render/image.hpp"

#include <optional>
#include <string>
#include <vector>

namespace sh {

struct BoxSeries {
  std::string label;
  std::vector<double> values;
  std::optional<double> reference;  ///< e.g. the paper's mean, drawn as a marker
};

struct BoxStats {
  double q1 = 0, median = 0, q3 = 0, whisker_lo = 0, whisker_hi = 0;
  std::vector<double> outliers;  ///< beyond 1.5 IQR from the box
};

/// Tukey's box: quartiles (type 7), whiskers at the most extreme values within 1.5 IQR.
BoxStats box_stats(const std::vector<double>& values);

/// Draws the plot. Throws std::runtime_error when SDL or the font cannot be initialised.
render::Image box_plot(const std::string& title, const std::string& y_label, const std::vector<BoxSeries>& series,
               int width = 900, int height = 520);

/// The font the plots and the HUD use (DejaVu Sans from fonts-dejavu-core).
inline constexpr const char* kDefaultFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

}  // namespace sh
