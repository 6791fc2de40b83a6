#pragma once
/// The numbers of one box of a Tukey box plot: what the study's statistics compute
/// (study/stats.hpp, box_stats) and what the renderer's box plots draw (render/boxplot.hpp).
#include <cstddef>
#include <vector>

namespace sh {

struct BoxStats {
  double q1 = 0, median = 0, q3 = 0, whisker_lo = 0, whisker_hi = 0;
  std::vector<double> outliers;  ///< beyond 1.5 IQR from the box, ascending
  std::size_t count = 0;         ///< values the box summarises (0: nothing to draw)
};

}  // namespace sh
