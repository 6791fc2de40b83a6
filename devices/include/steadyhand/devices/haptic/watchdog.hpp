#pragma once
/// The haptic thread's watchdog: decides, every tick, whether the wrench must be zeroed, counts
/// why, and keeps a one-line message of the last fault for the game loop. Allocation-free.
#include "steadyhand/devices/device.hpp"

#include <cstdint>

namespace sh {

/// Why a tick's wrench was zeroed: a bit set.
enum WatchdogReason : std::uint32_t {
  kWatchdogOverrun = 1u << 0,         ///< the tick's compute time exceeded the budget
  kWatchdogMissedDeadline = 1u << 1,  ///< the tick finished after the next tick's deadline
  kWatchdogDeviceFault = 1u << 2,     ///< the device sample carried a fault
  kWatchdogNonFinite = 1u << 3,       ///< a NaN/infinity in the input, the output or the state
  kWatchdogRecovery = 1u << 4,        ///< held at zero for a few ticks after an overrun or miss
};

/// "overrun", "missed-deadline", "device-fault", "non-finite", "recovery" for a single bit.
const char* watchdog_reason_name(std::uint32_t bit) noexcept;

/// What the watchdog sees of one tick.
struct WatchdogInput {
  std::uint64_t tick = 0;
  std::int64_t compute_ns = 0;  ///< wake-up to wrench ready, ns
  bool missed_deadline = false;
  DeviceFault device_fault = DeviceFault::None;
  const char* device_message = "";  ///< Device::fault_message() when device_fault
  bool non_finite = false;
};

/// Counters and the last fault, plain data (copied into the snapshot).
struct WatchdogStatus {
  std::uint64_t overruns = 0;
  std::uint64_t missed_deadlines = 0;
  std::uint64_t device_faults = 0;       ///< ticks with a device fault
  std::uint64_t non_finite = 0;          ///< ticks with a non-finite value
  std::uint64_t zeroed_ticks = 0;        ///< ticks whose wrench was zeroed, for any reason
  std::uint32_t last_reasons = 0;        ///< the reasons of the last tick (0: it rendered)
  std::uint32_t last_fault_reasons = 0;  ///< the reasons of the last zeroed tick
  std::uint64_t last_fault_tick = 0;
  DeviceFault last_device_fault = DeviceFault::None;
  /// The last fault in words, NUL-terminated, e.g. "tick 1234: overrun (compute 3012 us > 900 us),
  /// missed-deadline"; "" before any fault.
  char message[192] = {};
};

class Watchdog {
 public:
  /// `budget_ns`: the compute-time budget; `recovery_ticks`: ticks held at zero after an overrun
  /// or a missed deadline (the next tick follows a gap in time, so its velocity-dependent terms
  /// are not trusted).
  Watchdog(std::int64_t budget_ns, int recovery_ticks) noexcept;

  /// The reasons to zero this tick's wrench (0: render it). Updates the counters and message.
  std::uint32_t check(const WatchdogInput& in) noexcept;

  const WatchdogStatus& status() const noexcept { return s_; }
  std::int64_t budget_ns() const noexcept { return budget_ns_; }

 private:
  std::int64_t budget_ns_;
  int recovery_ticks_;
  int hold_ = 0;
  WatchdogStatus s_;
};

}  // namespace sh
