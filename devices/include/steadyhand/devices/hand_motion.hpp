#pragma once
/// Hand-target motion shared by the interactive inputs (mouse, gamepad, 3-D mouse): the view frame
/// they map screen directions through, a hand twist, and its integration. Units: mm, rad, s.
#include "steadyhand/constraints/types.hpp"

namespace sh {

/// The camera's frame in world coordinates (unit, orthogonal, right-handed: right × forward = up).
/// Default: screen right = world +x, screen up = world +z, looking into the screen along +y.
struct ViewFrame {
  Vec3 right = Vec3::UnitX();
  Vec3 up = Vec3::UnitZ();
  Vec3 forward = Vec3::UnitY();  ///< into the screen (depth)
};

/// A hand velocity: linear (mm/s) and angular (rad/s), world frame.
struct HandTwist {
  Vec3 v = Vec3::Zero();
  Vec3 w = Vec3::Zero();
};

/// The two tilt axes of a ring whose axis is q·(+z): t1 is the screen-up direction with its
/// component along the ring axis removed (screen-right when the axis points up the screen), and
/// t2 = axis × t1. Rotating about t1 swings the ring axis across the screen, about t2 up and down.
void tilt_axes(const Quat& q, const ViewFrame& view, Vec3* t1, Vec3* t2) noexcept;

/// The hand after moving with `t` for dt seconds: p += v·dt, q = exp(w·dt) ⊗ q (normalised).
Pose integrate_hand(const Pose& hand, const HandTwist& t, double dt) noexcept;

}  // namespace sh
