#pragma once
/// The scripted participant as a Device, for the haptic thread: each exchange() asks the
/// participant for the next hand target from the session as it is now.
#include "steadyhand/devices/device.hpp"
#include "steadyhand/devices/participant/model.hpp"

namespace sh {

class ScriptedDevice final : public Device {
 public:
  /// `session` must outlive the device and be stepped by the same thread that calls exchange()
  /// (between steps: the participant reads the pathway and the last tick's tool).
  /// `index`: the participant's index in its population, for settings().
  ScriptedDevice(const Session& session, const ParticipantParams& params, std::uint64_t seed, std::uint64_t index = 0);

  /// name "scripted", InputKind::HandTarget, 6 sensed and 0 actuated DOF.
  DeviceCapabilities capabilities() const noexcept override;

  /// The wrench is ignored: it already acts on the simulated handle inside the session step.
  DeviceSample exchange(const Wrench& wrench) noexcept override;

  /// The participant's index and every parameter, so that a recording says who made it.
  std::vector<std::pair<std::string, double>> settings() const override;

  const ScriptedParticipant& participant() const noexcept { return participant_; }

 private:
  const Session& session_;
  ScriptedParticipant participant_;
  double dt_;
  std::uint64_t index_;
};

}  // namespace sh
