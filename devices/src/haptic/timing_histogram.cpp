#include "steadyhand/devices/haptic/timing_histogram.hpp"
#include "steadyhand/base/errors.hpp"

#include <algorithm>
#include <cmath>

namespace sh {

TimingHistogram::TimingHistogram(std::int64_t bin_ns, int bins) : bin_ns_(bin_ns) {
  SH_DEMAND(bin_ns > 0 && bins > 0, "bin width and count must be > 0");
  bins_.assign(static_cast<std::size_t>(bins) + 1, 0);  // + the overflow bin
}

void TimingHistogram::add(std::int64_t ns) noexcept {
  if (ns < 0) ns = 0;
  const std::int64_t i = std::min<std::int64_t>(ns / bin_ns_, static_cast<std::int64_t>(bins_.size()) - 1);
  ++bins_[static_cast<std::size_t>(i)];
  if (count_ == 0) {
    min_ = max_ = ns;
  } else {
    min_ = std::min(min_, ns);
    max_ = std::max(max_, ns);
  }
  sum_ += ns;
  ++count_;
}

double TimingHistogram::quantile_ns(double q) const noexcept {
  if (count_ == 0) return 0.0;
  q = std::clamp(q, 0.0, 1.0);
  // The rank of the wanted value, 1-based: ⌈q·n⌉, at least 1.
  const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= rank) {
      if (i + 1 == bins_.size()) return static_cast<double>(max_);
      const double centre = (static_cast<double>(i) + 0.5) * static_cast<double>(bin_ns_);
      return std::clamp(centre, static_cast<double>(min_), static_cast<double>(max_));
    }
  }
  return static_cast<double>(max_);
}

void TimingHistogram::reset() noexcept {
  std::fill(bins_.begin(), bins_.end(), 0);
  count_ = 0;
  min_ = max_ = sum_ = 0;
}

}  // namespace sh
