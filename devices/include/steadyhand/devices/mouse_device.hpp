#pragma once
/// Mouse and keyboard → hand target (InputKind::HandTarget: it drives the simulated handle).
///
/// Mapping (ViewFrame right/up/forward; t1, t2 the ring's tilt axes from tilt_axes(); pixels as
/// SDL reports them, +dx right, +dy down; k = rad_per_px):
///
///   | input                              | hand motion                                         |
///   |------------------------------------|-----------------------------------------------------|
///   | mouse motion (dx, dy) px           | p += mm_per_px · (dx·right − dy·up)                 |
///   | shift + mouse motion               | p += mm_per_px · (dx·right − dy·forward)            |
///   |                                    |   (mouse pushed away = into the screen)             |
///   | wheel n notches (+ away from you)  | p += wheel_mm · n · forward                         |
///   | right-drag (dx, dy) px             | q ← exp(−k·(dx·t1 + dy·t2)) ⊗ q: the ring axis      |
///   |                                    |   turns by k·|d| rad; with the axis into the screen |
///   |                                    |   its far end follows the drag (right → right,      |
///   |                                    |   up → up); the position does not move              |
///   | ← → ↑ ↓ (and repeats)              | p ± nudge_mm along right / up                       |
///   | PageUp / PageDown                  | p ± depth_step_mm along forward (into / out of)     |
///   | R                                  | hand = home (threaded at the start of the pathway)  |
///   | left button held                   | buttons bit 0 (primary)                             |
///
/// Mouse motion is relative (xrel/yrel): the game uses SDL's relative mouse mode.
#include "steadyhand/devices/hand_motion.hpp"
#include "steadyhand/devices/input_event.hpp"
#include "steadyhand/devices/interactive_device.hpp"

#include <cstdint>

namespace sh {

/// The scales of the mouse and keyboard mapping.
struct MouseMapping {
  double mm_per_px = 0.1;      ///< view-plane (and shift-depth) motion per pixel, mm/px, > 0
  double wheel_mm = 2.0;       ///< depth per wheel notch, mm
  double rad_per_px = 0.005;   ///< right-drag tilt per pixel, rad/px
  double nudge_mm = 1.0;       ///< per arrow-key press, mm
  double depth_step_mm = 2.0;  ///< per PageUp/PageDown press, mm
};

/// Throws InputError naming the first scale that is not finite and positive.
void validate(const MouseMapping& m);

/// The mapping as a small state machine (it remembers shift and the left button).
class MouseMapper {
 public:
  MouseMapper(const MouseMapping& m, const ViewFrame& view, const Pose& home) noexcept
      : m_(m), view_(view), home_(home) {}

  /// The hand after event `e` (see the table above). noexcept, no allocation.
  Pose apply(const Pose& hand, const InputEvent& e) noexcept;

  /// bit 0: left button held.
  std::uint32_t buttons() const noexcept { return left_ ? 1U : 0U; }
  const ViewFrame& view() const noexcept { return view_; }

 private:
  MouseMapping m_;
  ViewFrame view_;
  Pose home_;
  bool shift_ = false;
  bool left_ = false;
};

/// The mouse and keyboard as a device: name "mouse", InputKind::HandTarget, 6 sensed and 0
/// actuated DOF. feed() on the main thread; exchange() (haptic thread) returns the latest hand.
class MouseDevice final : public InteractiveDevice {
 public:
  /// Throws InputError for an invalid mapping.
  MouseDevice(const MouseMapping& m, const ViewFrame& view, const Pose& home);

  DeviceCapabilities capabilities() const noexcept override;
  void feed(const SDL_Event& e) noexcept override;
  /// The same, for an event already converted (tests, replays).
  void feed(const InputEvent& e) noexcept;

 private:
  MouseMapper mapper_;
};

}  // namespace sh
