#pragma once
/// A fixed-bin histogram of durations: 1 µs bins from 0 up to a limit (5 ms by default), plus an
/// overflow bin; the exact minimum, maximum and sum are kept beside it. All storage is allocated
/// at construction, so add() is allocation-free and O(1).
#include <cstdint>
#include <vector>

namespace sh {

class TimingHistogram {
 public:
  /// `bins` bins of `bin_ns` each (default 5000 × 1 µs = 5 ms); both > 0 (ProgramError).
  explicit TimingHistogram(std::int64_t bin_ns = 1000, int bins = 5000);

  /// Adds one duration, ns (negative values count as 0). noexcept, no allocation.
  void add(std::int64_t ns) noexcept;

  std::uint64_t count() const noexcept { return count_; }
  /// Exact extremes and mean of what was added, ns (0 when empty).
  std::int64_t min_ns() const noexcept { return count_ ? min_ : 0; }
  std::int64_t max_ns() const noexcept { return count_ ? max_ : 0; }
  double mean_ns() const noexcept { return count_ ? static_cast<double>(sum_) / static_cast<double>(count_) : 0.0; }
  /// The q-quantile (q in [0, 1]), ns: the centre of the bin holding the ⌈q·count⌉-th value,
  /// clamped to [min, max]; the exact maximum for a value in the overflow bin. 0 when empty.
  double quantile_ns(double q) const noexcept;
  /// Values ≥ the histogram's limit.
  std::uint64_t overflow() const noexcept { return bins_.back(); }
  std::int64_t bin_ns() const noexcept { return bin_ns_; }
  /// Count in bin i (the last bin is the overflow).
  const std::vector<std::uint64_t>& bins() const noexcept { return bins_; }

  void reset() noexcept;

 private:
  std::int64_t bin_ns_;
  std::vector<std::uint64_t> bins_;
  std::uint64_t count_ = 0;
  std::int64_t min_ = 0;
  std::int64_t max_ = 0;
  std::int64_t sum_ = 0;
};

}  // namespace sh
