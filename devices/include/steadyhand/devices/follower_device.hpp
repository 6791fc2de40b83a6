#pragma once
/// The kinematic path follower (engine/follower.hpp) as a Device: no hardware, for benchmarks,
/// headless runs and tests. It reads the session's pathway each tick, so it must be driven by the
/// thread that steps that session (the haptic thread does both, between steps).
#include "steadyhand/devices/device.hpp"
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/session.hpp"

#include <cstdint>

namespace sh {

/// Declares InputKind::ToolPose: the follower's pose is the tool pose; the wrench is ignored
/// (nothing is actuated, so saturation renders zero).
class FollowerDevice : public Device {
 public:
  /// `session` must outlive the device. The seed gives the follower's wobble.
  FollowerDevice(const Session& session, const FollowerSettings& settings, std::uint64_t seed);

  DeviceCapabilities capabilities() const noexcept override;
  DeviceSample exchange(const Wrench& wrench) noexcept override;
  /// Every setting of the follower (FollowerSettings), by name.
  std::vector<std::pair<std::string, double>> settings() const override;

  /// The last wrench handed to exchange() (what the haptic thread rendered), N and N·mm.
  const Wrench& last_wrench() const noexcept { return last_wrench_; }

 protected:
  const Session& session_;
  FollowerSettings settings_;
  PathFollower follower_;
  double dt_;
  Wrench last_wrench_;
};

/// The same follower pose declared as InputKind::HandTarget: the session's simulated handle
/// follows it through the virtual coupling and the constraint acts on the handle.
class HandleFollowerDevice final : public FollowerDevice {
 public:
  using FollowerDevice::FollowerDevice;
  DeviceCapabilities capabilities() const noexcept override;
};

}  // namespace sh
