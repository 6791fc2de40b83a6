#pragma once
/// The haptic loop's timing statistics: histograms of the period (wake-up to wake-up), the
/// lateness (wake-up after the deadline) and the compute time (wake-up to wrench ready), and the
/// counters of missed and skipped deadlines. Written by the haptic thread only; read it after the
/// thread has stopped (the live counters are also in the snapshot).
#include "steadyhand/devices/haptic/timing_histogram.hpp"

#include <cstdint>

namespace sh {

/// Plain counters, copied into every snapshot.
struct LoopCounters {
  std::uint64_t ticks = 0;              ///< ticks run (= session ticks stepped by this thread)
  std::uint64_t missed_deadlines = 0;   ///< ticks that finished after the next tick's deadline
  std::uint64_t skipped_deadlines = 0;  ///< deadlines skipped after a miss: not simulated
  std::uint64_t overruns = 0;           ///< ticks whose compute time exceeded the budget
  std::int64_t last_period_ns = 0;
  std::int64_t last_lateness_ns = 0;
  std::int64_t last_compute_ns = 0;
  std::int64_t max_lateness_ns = 0;
  std::int64_t max_compute_ns = 0;
};

struct LoopTiming {
  TimingHistogram period;    ///< wake-up to wake-up, ns (one fewer sample than ticks)
  TimingHistogram lateness;  ///< wake-up minus deadline, ns (≥ 0)
  TimingHistogram compute;   ///< wake-up to the wrench ready, ns
  TimingHistogram jitter;    ///< |period − nominal period|, ns
  LoopCounters counters;

  /// Missed deadlines as a percentage of ticks.
  double missed_percent() const noexcept {
    return counters.ticks ? 100.0 * static_cast<double>(counters.missed_deadlines) / static_cast<double>(counters.ticks)
                          : 0.0;
  }
};

}  // namespace sh
