#include "steadyhand/devices/device.hpp"

namespace sh {

const char* device_fault_name(DeviceFault f) noexcept {
  switch (f) {
    case DeviceFault::None:
      return "none";
    case DeviceFault::Timeout:
      return "timeout";
    case DeviceFault::Nack:
      return "nack";
    case DeviceFault::BadPacket:
      return "bad-packet";
    case DeviceFault::FaultVector:
      return "fault-vector";
    case DeviceFault::Disconnected:
      return "disconnected";
    case DeviceFault::NonFinite:
      return "non-finite";
    case DeviceFault::NotReady:
      return "not-ready";
  }
  return "?";
}

Wrench saturate(const Wrench& w, const DeviceCapabilities& caps, const Quat& tool_q) noexcept {
  if (!all_finite(w) || !tool_q.coeffs().allFinite()) return Wrench{};
  Wrench out = w;
  if (caps.drops_axial_torque) {
    const Vec3 axis = (tool_q.normalized() * Vec3::UnitZ());
    out.torque -= out.torque.dot(axis) * axis;
  }
  const double fn = out.force.norm();
  if (fn > caps.max_force_N) out.force *= caps.max_force_N > 0 ? caps.max_force_N / fn : 0.0;
  const double tn = out.torque.norm();
  if (tn > caps.max_torque_Nmm) out.torque *= caps.max_torque_Nmm > 0 ? caps.max_torque_Nmm / tn : 0.0;
  return out;
}

}  // namespace sh
