#include "steadyhand/devices/scripted_device.hpp"

namespace sh {

ScriptedDevice::ScriptedDevice(const Session& session, const ParticipantParams& params, std::uint64_t seed)
    : session_(session), participant_(params, seed, session.model().params.dt), dt_(session.model().params.dt) {}

DeviceCapabilities ScriptedDevice::capabilities() const noexcept {
  return {.name = "scripted", .input = InputKind::HandTarget};  // 6 DOF sensed, none actuated
}

DeviceSample ScriptedDevice::exchange(const Wrench& /*wrench*/) noexcept {
  DeviceSample s;
  s.pose = participant_.next(session_, dt_);
  return s;
}

}  // namespace sh
