#include "steadyhand/devices/mouse_device.hpp"
#include "steadyhand/base/errors.hpp"

#include "steadyhand/constraints/so3.hpp"

#include <cmath>
#include <string>

namespace sh {

void validate(const MouseMapping& m) {
  const struct {
    const char* name;
    double v;
  } scales[] = {{"mm_per_px", m.mm_per_px},
                {"wheel_mm", m.wheel_mm},
                {"rad_per_px", m.rad_per_px},
                {"nudge_mm", m.nudge_mm},
                {"depth_step_mm", m.depth_step_mm}};
  for (const auto& s : scales)
    if (!std::isfinite(s.v) || s.v <= 0)
      throw InputError(std::string("mouse mapping: ") + s.name + " must be finite and > 0 (got " + std::to_string(s.v) +
                       ")");
}

Pose MouseMapper::apply(const Pose& hand, const InputEvent& e) noexcept {
  Pose out = hand;
  switch (e.kind) {
    case InputEventKind::MouseMotion:
      if (e.right) {
        Vec3 t1, t2;
        tilt_axes(hand.q, view_, &t1, &t2);
        out.q = (exp_map(-m_.rad_per_px * (e.dx * t1 + e.dy * t2)) * hand.q).normalized();
      } else {
        const Vec3& vertical = shift_ ? view_.forward : view_.up;
        out.p += m_.mm_per_px * (e.dx * view_.right - e.dy * vertical);
      }
      break;
    case InputEventKind::MouseButton:
      if (e.button == 1) left_ = e.down;
      break;
    case InputEventKind::MouseWheel:
      out.p += m_.wheel_mm * e.wheel * view_.forward;
      break;
    case InputEventKind::Key:
      if (e.key == InputKey::Shift) {
        shift_ = e.down;
        break;
      }
      if (!e.down) break;
      switch (e.key) {
        case InputKey::R:
          out = home_;
          break;
        case InputKey::Left:
          out.p -= m_.nudge_mm * view_.right;
          break;
        case InputKey::Right:
          out.p += m_.nudge_mm * view_.right;
          break;
        case InputKey::Up:
          out.p += m_.nudge_mm * view_.up;
          break;
        case InputKey::Down:
          out.p -= m_.nudge_mm * view_.up;
          break;
        case InputKey::PageUp:
          out.p += m_.depth_step_mm * view_.forward;
          break;
        case InputKey::PageDown:
          out.p -= m_.depth_step_mm * view_.forward;
          break;
        default:
          break;
      }
      break;
    default:
      break;
  }
  return out;
}

MouseDevice::MouseDevice(const MouseMapping& m, const ViewFrame& view, const Pose& home)
    : InteractiveDevice(home), mapper_((validate(m), m), view, home) {}

DeviceCapabilities MouseDevice::capabilities() const noexcept {
  return {.name = "mouse", .input = InputKind::HandTarget};  // 6 DOF sensed, none actuated
}

void MouseDevice::feed(const SDL_Event& e) noexcept { feed(to_input_event(e)); }

void MouseDevice::feed(const InputEvent& e) noexcept {
  if (e.kind == InputEventKind::None) return;
  publish(mapper_.apply(hand(), e), mapper_.buttons());
}

}  // namespace sh
