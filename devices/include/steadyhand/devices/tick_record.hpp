#pragma once
/// What the haptic thread hands to the recorder every tick, and the sink interface it hands it to.
#include "steadyhand/constraints/types.hpp"
#include "steadyhand/engine/replay_format.hpp"
#include "steadyhand/engine/session.hpp"

#include <cstdint>

namespace sh {

/// One tick: enough to replay it (the exact TickInput given to Session::step, including the
/// command applied at that tick and, for a device fault, the NaN pose that marks the tick
/// faulted) and to check the replay (the state hash after the step).
///
/// Not named TickRecord: that is the replay writer's record (engine/replay_format.hpp), and two
/// different classes of one name in one program break the one-definition rule.
struct HapticTickRecord {
  std::uint64_t tick = 0;          ///< Session tick index (the simulation clock)
  TickInput input;
  std::uint64_t state_hash = 0;    ///< Session::state_hash() after the step
  Vec3 tool_p = Vec3::Zero();      ///< the tool position after the step, mm (a replay keyframe's readable part)
  Wrench wrench;                   ///< the session's wrench of the step (before saturation), N, N·mm
  double separation_mm = 0.0;      ///< the contact separation of the step, mm
  Phase phase = Phase::Waiting;    ///< the session phase after the step
  Wrench rendered;                 ///< the saturated wrench sent to the device on the next tick
  std::uint32_t watchdog = 0;      ///< WatchdogReason bits (0: the wrench was rendered)
  std::int64_t deadline_ns = 0;    ///< CLOCK_MONOTONIC deadline of the tick, ns
  std::int64_t wake_ns = 0;        ///< CLOCK_MONOTONIC wake-up time of the tick (≥ deadline), ns
};

/// The replay writer's record of the same tick (what RecordingWriter::push takes).
inline TickRecord to_replay_record(const HapticTickRecord& h) noexcept {
  TickRecord r;
  r.tick = h.tick;
  r.input = h.input;
  r.state_hash = h.state_hash;
  r.tool_p = h.tool_p;
  r.wrench = h.wrench;
  r.separation_mm = h.separation_mm;
  r.phase = h.phase;
  return r;
}

/// Receives every tick's record on the haptic thread. on_tick() must be wait-free: no locks, no
/// allocation, no I/O, no blocking; push into a lock-free queue and return (drop and count when
/// full rather than wait).
class TickSink {
 public:
  virtual ~TickSink() = default;
  virtual void on_tick(const HapticTickRecord& r) noexcept = 0;
};

}  // namespace sh
