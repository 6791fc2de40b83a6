#include "steadyhand/devices/follower_device.hpp"

namespace sh {

FollowerDevice::FollowerDevice(const Session& session, const FollowerSettings& settings, std::uint64_t seed)
    : session_(session), settings_(settings), follower_(settings, seed), dt_(session.model().params.dt) {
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

std::vector<std::pair<std::string, double>> FollowerDevice::settings() const {
  const FollowerSettings& s = settings_;
  return {{"speed_mm_s", s.speed_mm_s}, {"start_arc_mm", s.start_arc_mm},
          {"lag_s", s.lag_s},           {"lateral_offset_mm", s.lateral_offset_mm},
          {"wobble_mm", s.wobble_mm},   {"wobble_hz", s.wobble_hz},
          {"tilt_rad", s.tilt_rad},     {"noise_mm", s.noise_mm}};
}

DeviceCapabilities HandleFollowerDevice::capabilities() const noexcept {
  DeviceCapabilities c = FollowerDevice::capabilities();
  c.name = "handle-follower";
  c.input = InputKind::HandTarget;
  return c;
}

}  // namespace sh
