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
#include <vector>

namespace sh {

struct HapticSnapshot {
  /// Most control points a snapshot carries: every pathway's (kMaxPathwayPoints).
  static constexpr int kMaxControlPoints = kMaxPathwayPoints;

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
  /// The closest centreline point of this tick: segment (−1: none) and position t along it. With
  /// the control points it gives the progress along the wire (snapshot_wire).
  int closest_segment = -1;
  double closest_t = 0.0;
  bool has_target = false;  ///< the session found a closest point this tick (target is meaningful)
  bool threaded = false;
  bool paused = false;
  bool input_fault = false;  ///< the session saw a non-finite input this tick
  std::uint32_t buttons = 0;
  Metrics metrics;
  LoopCounters timing;
  WatchdogStatus watchdog;
  /// The wire's control points after this tick's walk (mm): the centreline is their spline, which
  /// the game samples at its own rate (snapshot_wire), so the haptic thread does not.
  int control_point_count = 0;
  std::array<Vec3, kMaxControlPoints> control_points;
};

/// The wire of a snapshot, for the game loop: the whole centreline (spec.segments + 1 points, mm,
/// the bits the session's own pathway has) and the progress of the snapshot's closest point along
/// it, [0, 1], as Session::progress gives it. `spec` is the session's pathway. Allocates: off the
/// 1 kHz path.
struct SnapshotWire {
  std::vector<Vec3> centreline;
  double progress = 0.0;
};
SnapshotWire snapshot_wire(const HapticSnapshot& s, const PathwaySpec& spec);

/// Fills every field of `s` that comes from the session after its last step (session.last()):
/// tick, poses, constraint wrench, contact, phase, method, closest point, flags, metrics and the
/// control points, and sets valid. The
/// haptic thread adds the rest (wake time, rendered wrench, buttons, timing, watchdog). No
/// allocation.
void fill_from_session(HapticSnapshot& s, const Session& session) noexcept;

}  // namespace sh
