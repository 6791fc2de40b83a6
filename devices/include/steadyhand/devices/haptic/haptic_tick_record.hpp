#pragma once
/// What the haptic thread hands to the recorder every tick, and the sink interface it hands it to.
#include "steadyhand/constraints/types.hpp"
#include "steadyhand/engine/session.hpp"
#include "steadyhand/engine/tick_record.hpp"

#include <cstdint>

namespace sh {

/// One tick as the haptic thread hands it over: the replay writer's record (the exact TickInput
/// given to Session::step, including the command applied at that tick and, for a device fault,
/// the NaN pose that marks the tick faulted, and the state hash after the step) plus what only
/// the haptic thread knows.
///
/// Not named TickRecord: that is the replay writer's record (engine/tick_record.hpp), and two
/// different classes of one name in one program break the one-definition rule.
struct HapticTickRecord {
  TickRecord replay;             ///< make_tick_record(input, output): what RecordingWriter::push takes
  Wrench rendered;               ///< the saturated wrench sent to the device on the next tick
  std::uint32_t watchdog = 0;    ///< WatchdogReason bits (0: the wrench was rendered)
  std::int64_t deadline_ns = 0;  ///< CLOCK_MONOTONIC deadline of the tick, ns
  std::int64_t wake_ns = 0;      ///< CLOCK_MONOTONIC wake-up time of the tick (≥ deadline), ns
};

/// Receives every tick's record on the haptic thread. on_tick() must be wait-free: no locks, no
/// allocation, no I/O, no blocking; push into a lock-free queue and return (drop and count when
/// full rather than wait).
class TickSink {
 public:
  virtual ~TickSink() = default;
  virtual void on_tick(const HapticTickRecord& r) noexcept = 0;
};

}  // namespace sh
