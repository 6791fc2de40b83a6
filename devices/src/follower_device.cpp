#include "steadyhand/devices/follower_device.hpp"

namespace sh {

FollowerDevice::FollowerDevice(const Session& session, const FollowerSettings& settings, std::uint64_t seed)
    : session_(session), follower_(settings, seed), dt_(session.model().params.dt) {
  validate(settings);
}

DeviceCapabilities FollowerDevice::capabilities() const noexcept {
  return {.name = "follower", .input = InputKind::ToolPose};  // 6 DOF sensed, none actuated
}

DeviceSample FollowerDevice::exchange(const Wrench& wrench) noexcept {
  last_wrench_ = wrench;
  DeviceSample s;
  s.pose = follower_.next(session_.pathway(), dt_);
  return s;
}

DeviceCapabilities HandleFollowerDevice::capabilities() const noexcept {
  DeviceCapabilities c = FollowerDevice::capabilities();
  c.name = "handle-follower";
  c.input = InputKind::HandTarget;
  return c;
}

}  // namespace sh
