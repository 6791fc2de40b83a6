#pragma once
/// The haptic thread's state snapshot for rendering: fixed-size plain data, published every tick
/// through a triple buffer and read by the game loop at its own rate.
#include "steadyhand/constraints/method.hpp"
#include "steadyhand/constraints/types.hpp"
#include "steadyhand/devices/haptic/loop_timing.hpp"
#include "steadyhand/devices/haptic/watchdog.hpp"
#include "steadyhand/engine/collision.hpp"
#include "steadyhand/engine/metrics.hpp"
#include "steadyhand/engine/session.hpp"

#include <array>
#include <cstdint>

namespace sh {

struct HapticSnapshot {
  /// Most centreline points a snapshot carries; a longer centreline is subsampled evenly (its
  /// first and last points always kept).
  static constexpr int kMaxCentrelinePoints = 1025;

  bool valid = false;        ///< false until the first tick has been published
  std::uint64_t tick = 0;    ///< the session tick this snapshot follows
  std::int64_t wake_ns = 0;  ///< CLOCK_MONOTONIC wake-up time of that tick, ns
  Pose tool;                 ///< the ring's pose, mm
  Pose target;               ///< the constraint's target pose, mm
  Wrench constraint_wrench;  ///< what the session computed, N and N·mm
  Wrench rendered_wrench;    ///< what is sent to the device (saturated; zero on a fault)
  ContactResult contact;
  Phase phase = Phase::Waiting;
  Method method = Method::DFC6;
  double progress = 0.0;    ///< [0, 1] along the wire
  bool has_target = false;  ///< the session found a closest point this tick (target is meaningful)
  bool threaded = false;
  bool paused = false;
  bool input_fault = false;  ///< the session saw a non-finite input this tick
  std::uint32_t buttons = 0;
  Metrics metrics;
  LoopCounters timing;
  WatchdogStatus watchdog;
  int centreline_count = 0;                           ///< valid entries of `centreline`
  std::array<Vec3, kMaxCentrelinePoints> centreline;  ///< mm
};

/// Fills every field of `s` that comes from the session after its last step (session.last()):
/// tick, poses, constraint wrench, contact, phase, method, progress, flags, metrics and the
/// centreline (evenly subsampled when longer than the snapshot holds), and sets valid. The
/// haptic thread adds the rest (wake time, rendered wrench, buttons, timing, watchdog). No
/// allocation.
void fill_from_session(HapticSnapshot& s, const Session& session) noexcept;

}  // namespace sh
