#pragma once
/// Box plots like the paper's figures 5 and 6, drawn with SDL2's software renderer and SDL2_ttf
/// (no display needed) into an RGBA image. The statistics are computed elsewhere: this only draws.
#include "steadyhand/base/box_stats.hpp"
#include "steadyhand/render/image.hpp"

#include <optional>
#include <string>
#include <vector>

namespace sh {

/// One box of the plot: its label, its numbers (study/stats.hpp computes them from the values) and
/// an optional reference value.
struct BoxSeries {
  std::string label;
  BoxStats box;
  std::optional<double> reference;  ///< e.g. the paper's mean, drawn as a marker
};

/// Draws the plot. Throws std::runtime_error when SDL or the font cannot be initialised.
render::Image box_plot(const std::string& title, const std::string& y_label, const std::vector<BoxSeries>& series,
                       int width = 900, int height = 520);

/// The font the plots and the HUD use (DejaVu Sans from fonts-dejavu-core).
inline constexpr const char* kDefaultFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

}  // namespace sh
