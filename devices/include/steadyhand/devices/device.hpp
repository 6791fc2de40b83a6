#pragma once
/// One interface for every input device: the haptic thread knows nothing about which it drives.
/// Per-tick calls are noexcept, never allocate, never lock and never block longer than the tick
/// budget. Units: mm, N, N·mm, rad, s.
#include "steadyhand/constraints/types.hpp"
#include "steadyhand/engine/session_types.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace sh {

/// Why a device sample is not usable. Any fault makes the haptic thread render a zero wrench.
enum class DeviceFault : std::uint8_t {
  None = 0,
  Timeout,       ///< no reply within the tick budget
  Nack,          ///< the device refused the request
  BadPacket,     ///< wrong command or size in the reply
  FaultVector,   ///< the device reported a fault vector (e.g. its safety monitor tripped)
  Disconnected,  ///< the device is gone (socket error, SDL device removed, daemon gone)
  NonFinite,     ///< a NaN or infinity in the pose
  NotReady,      ///< not homed, not in force-control mode, not started
};

/// A short lower-case name of the fault ("timeout", "nack", …).
const char* device_fault_name(DeviceFault f) noexcept;

/// What a device can do.
struct DeviceCapabilities {
  const char* name = "";                  ///< "w5d", "mouse", "gamepad", "spacenav", "scripted", "follower"
  InputKind input = InputKind::ToolPose;  ///< what its pose means for the session
  int sensed_dof = 6;
  int actuated_dof = 0;                         ///< 0: no force feedback (the wrench drives the simulated handle)
  double max_force_N = 0.0;                     ///< saturation of the rendered force (per vector norm)
  double max_torque_Nmm = 0.0;                  ///< saturation of the rendered torque
  bool drops_axial_torque = false;              ///< the torque about the tool's +z cannot be rendered
  Vec3 workspace_min = Vec3::Constant(-150.0);  ///< mm, device frame
  Vec3 workspace_max = Vec3::Constant(150.0);
};

/// One tick's sample.
struct DeviceSample {
  Pose pose;                  ///< tool pose or hand target (see DeviceCapabilities::input)
  std::uint32_t buttons = 0;  ///< bit 0: primary, bit 1: secondary, …
  DeviceFault fault = DeviceFault::None;
};

class Device {
 public:
  virtual ~Device() = default;

  virtual DeviceCapabilities capabilities() const noexcept = 0;

  /// Called once per tick by the haptic thread: render `wrench` (world frame; already saturated
  /// to the capabilities and with non-finite values replaced by zero — never re-sent stale) and
  /// return the pose for this tick. For request/reply devices (W5D) the wrench rides on the
  /// request and the reply carries the new pose.
  virtual DeviceSample exchange(const Wrench& wrench) noexcept = 0;

  /// Makes the device safe (zero force, disabled where possible). Idempotent; may block briefly.
  virtual void stop() noexcept {}

  /// The last fault, in words (one line), or "" when none.
  virtual const char* fault_message() const noexcept { return ""; }

  /// The device's settings by name, for a recording's header (information: a replay never reads
  /// them). None by default.
  virtual std::vector<std::pair<std::string, double>> settings() const { return {}; }
};

/// Saturates a wrench to the device's limits (force and torque norms) and drops the axial torque
/// when the device cannot render it; any non-finite component makes the whole wrench zero.
Wrench saturate(const Wrench& w, const DeviceCapabilities& caps, const Quat& tool_q) noexcept;

}  // namespace sh
