#pragma once
/// Basic geometric types of the constraint core. Units: mm, N, N·mm, rad, s.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sh {

using Vec3 = Eigen::Vector3d;
/// Unit quaternion (w, x, y, z) mapping the tool (ring) frame to the world frame.
using Quat = Eigen::Quaterniond;

/// A rigid pose: position in mm (world frame) and orientation tool→world.
struct Pose {
  Vec3 p = Vec3::Zero();
  Quat q = Quat::Identity();
};

/// A wrench on the tool: force in N, torque in N·mm, both in the world frame.
struct Wrench {
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
};

/// True when every component of the pose is finite.
inline bool all_finite(const Pose& x) noexcept { return x.p.allFinite() && x.q.coeffs().allFinite(); }
inline bool all_finite(const Wrench& w) noexcept { return w.force.allFinite() && w.torque.allFinite(); }

}  // namespace sh
