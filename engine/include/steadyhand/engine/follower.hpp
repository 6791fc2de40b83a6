#pragma once
/// A kinematic path follower: the built-in input of headless runs. It steers the tool along the
/// moving centreline at a set speed, with a lateral offset, a lag (a first-order filter on where
/// it aims) and a seeded wobble in position and orientation. It ignores the wrench: the tool goes
/// where the follower puts it.
#include "steadyhand/constraints/types.hpp"
#include "steadyhand/engine/pathway.hpp"
#include "steadyhand/engine/rng.hpp"

namespace sh {

struct FollowerSettings {
  double speed_mm_s = 15.0;        ///< progress along the wire, mm/s
  double start_arc_mm = 4.0;       ///< where along the wire it starts, mm
  double lag_s = 0.12;             ///< time constant of the filter between aim and tool, s
  double lateral_offset_mm = 0.8;  ///< constant offset from the centreline, mm
  double wobble_mm = 1.6;          ///< amplitude of the lateral wobble, mm
  double wobble_hz = 0.6;          ///< its main frequency, Hz
  double tilt_rad = 0.2;           ///< amplitude of the orientation wobble, rad
  double noise_mm = 0.6;           ///< amplitude of the smoothed random part of the wobble, mm
};

/// Throws InputError naming the first setting out of range.
void validate(const FollowerSettings& s);

class PathFollower {
 public:
  PathFollower(const FollowerSettings& settings, std::uint64_t seed);

  /// The tool pose for the next tick, given the pathway as it is now (before the tick's step).
  /// No allocation.
  Pose next(const Pathway& pathway, double dt) noexcept;

 private:
  FollowerSettings s_;
  Rng rng_;
  double t_ = 0.0;
  double phase_[4];
  Vec3 noise_ = Vec3::Zero();
  Vec3 tilt_noise_ = Vec3::Zero();
  Pose tool_;
  bool started_ = false;
};

/// The point and unit tangent of a polyline at arc length s (clamped to the ends), mm.
void point_at_arc(std::span<const Vec3> pts, std::span<const double> arc, double s, Vec3* point,
                  Vec3* tangent) noexcept;

}  // namespace sh
