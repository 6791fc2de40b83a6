#include "steadyhand/devices/scripted_device.hpp"

namespace sh {

ScriptedDevice::ScriptedDevice(const Session& session, const ParticipantParams& params, std::uint64_t seed,
                               std::uint64_t index)
    : session_(session),
      participant_(params, seed, session.model().params.dt),
      dt_(session.model().params.dt),
      index_(index) {}

std::vector<std::pair<std::string, double>> ScriptedDevice::settings() const {
  std::vector<std::pair<std::string, double>> s{{"participant", static_cast<double>(index_)}};
  for (const ParticipantParamField& f : participant_param_fields())
    s.emplace_back(f.key, participant_.params().*(f.member));
  return s;
}

DeviceCapabilities ScriptedDevice::capabilities() const noexcept {
  return {.name = "scripted", .input = InputKind::HandTarget};  // 6 DOF sensed, none actuated
}

DeviceSample ScriptedDevice::exchange(const Wrench& /*wrench*/) noexcept {
  DeviceSample s;
  s.pose = participant_.next(session_, dt_);
  return s;
}

}  // namespace sh
