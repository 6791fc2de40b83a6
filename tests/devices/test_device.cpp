// Device safety: saturation to limits, the axial torque dropped, non-finite wrenches zeroed.
#include "steadyhand/devices/device.hpp"

#include "steadyhand/constraints/so3.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace sh {
namespace {

DeviceCapabilities w5d_like() {
  DeviceCapabilities c;
  c.actuated_dof = 5;
  c.max_force_N = 4.0;
  c.max_torque_Nmm = 150.0;
  c.drops_axial_torque = true;
  return c;
}

TEST(Saturate, ClampsForceAndTorqueNormsToTheLimits) {
  Wrench w;
  w.force = Vec3(30, 40, 0);
  w.torque = Vec3(0, 300, 0);
  const Wrench s = saturate(w, w5d_like(), Quat::Identity());
  EXPECT_NEAR(s.force.norm(), 4.0, 1e-12);
  EXPECT_NEAR((s.force.normalized() - w.force.normalized()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.torque.norm(), 150.0, 1e-12);
}

TEST(Saturate, DropsTheTorqueAboutTheToolAxis) {
  Wrench w;
  w.torque = Vec3(1, 2, 3);
  const Quat q = exp_map(Vec3(0.3, -0.2, 0.5));
  const Wrench s = saturate(w, w5d_like(), q);
  EXPECT_NEAR(s.torque.dot(q * Vec3::UnitZ()), 0.0, 1e-12);
  EXPECT_NEAR((s.torque - (w.torque - w.torque.dot(q * Vec3::UnitZ()) * (q * Vec3::UnitZ()))).norm(), 0.0, 1e-12);
}

TEST(Saturate, AnyNonFiniteValueZeroesTheWholeWrench) {
  Wrench w;
  w.force = Vec3(1, 0, 0);
  w.torque = Vec3(0, std::numeric_limits<double>::quiet_NaN(), 0);
  const Wrench s = saturate(w, w5d_like(), Quat::Identity());
  EXPECT_EQ(s.force, Vec3::Zero());
  EXPECT_EQ(s.torque, Vec3::Zero());
}

}  // namespace
}  // namespace sh
