#pragma once
/// A gamepad through SDL2's SDL_GameController API → hand target (InputKind::HandTarget).
/// The sticks and triggers command hand velocities, integrated with integrate_hand() once per
/// frame on the main thread (update(dt)); the haptic thread reads the latest hand.
///
/// Response curve: an axis a ∈ [−1, 1] (triggers [0, 1]) is shaped as
///   s(a) = sign(a) · ((|a| − dead_zone) / (1 − dead_zone))^exponent   for |a| > dead_zone,
///   s(a) = 0                                                           otherwise,
/// so the dead zone removes stick drift, the output is continuous at its edge and reaches ±1 at
/// full deflection, and exponent > 1 gives fine control near the centre.
///
/// Mapping (SDL axes: stick x + right, stick y + down; ViewFrame right/up/forward; t1, t2 the
/// ring's tilt axes from tilt_axes()):
///
///   | control                   | hand velocity                                          |
///   |---------------------------|--------------------------------------------------------|
///   | left stick (lx, ly)       | v += max_speed_mm_s · (s(lx)·right − s(ly)·up)          |
///   | triggers (lt, rt)         | v += max_depth_speed_mm_s · (s(rt) − s(lt)) · forward   |
///   |                           |   (right trigger into the screen, left out)            |
///   | right stick (rx, ry)      | w = −max_tilt_rate_rad_s · (s(rx)·t1 + s(ry)·t2): the   |
///   |                           |   ring axis turns like a right-drag of the mouse       |
///   |                           |   (stick right → far end right, stick up → up)         |
///   | Y (north) button          | hand = home (re-centre)                                |
///   | A (south) button held     | buttons bit 0 (primary)                                |
///
/// The first controller present is opened; later ones are ignored. Unplugging it makes the
/// device report DeviceFault::Disconnected (the hand holds still) until one is plugged in.
#include "steadyhand/devices/hand_motion.hpp"
#include "steadyhand/devices/input_event.hpp"
#include "steadyhand/devices/interactive_device.hpp"

#include <cstdint>
#include <string>

namespace sh {

/// Dead zone, curve and scales of the gamepad mapping.
struct GamepadMapping {
  double dead_zone = 0.15;             ///< fraction of full deflection, [0, 0.9]
  double exponent = 2.0;               ///< response-curve exponent, [1, 4]
  double max_speed_mm_s = 50.0;        ///< view-plane speed at full deflection, mm/s, > 0
  double max_depth_speed_mm_s = 30.0;  ///< depth speed at a full trigger, mm/s, > 0
  double max_tilt_rate_rad_s = 1.0;    ///< tilt rate at full deflection, rad/s, > 0
  double max_dt_s = 0.1;               ///< a longer frame is integrated as this long, s, > 0
};

/// Throws InputError naming the first setting out of its range.
void validate(const GamepadMapping& m);

/// The controller's state, normalised: sticks [−1, 1], triggers [0, 1].
struct GamepadAxes {
  double lx = 0, ly = 0, rx = 0, ry = 0;
  double lt = 0, rt = 0;
  bool recentre = false;  ///< the re-centre button (Y) is down
  bool primary = false;   ///< the primary button (A) is down
};

/// An SDL axis value (−32768 … 32767) as [−1, 1].
double gamepad_axis(std::int16_t raw) noexcept;

/// The response curve s(a) above (a clamped to [−1, 1]).
double gamepad_shape(const GamepadMapping& m, double a) noexcept;

/// The hand velocity for `axes` with the hand at orientation `hand_q`.
HandTwist gamepad_twist(const GamepadMapping& m, const ViewFrame& view, const Quat& hand_q,
                        const GamepadAxes& axes) noexcept;

/// name "gamepad", InputKind::HandTarget, 6 sensed and 0 actuated DOF.
class GamepadDevice final : public InteractiveDevice {
 public:
  /// Initialises SDL's game-controller subsystem and opens the first controller. Throws
  /// InputError with a one-line message when none is connected (or the mapping is
  /// invalid), std::runtime_error when SDL cannot initialise it.
  GamepadDevice(const GamepadMapping& m, const ViewFrame& view, const Pose& home);
  ~GamepadDevice() override;
  GamepadDevice(const GamepadDevice&) = delete;
  GamepadDevice& operator=(const GamepadDevice&) = delete;

  DeviceCapabilities capabilities() const noexcept override;
  /// Controller plugged in / removed.
  void feed(const SDL_Event& e) noexcept override;
  void feed(const InputEvent& e) noexcept;
  /// Reads the controller's current axes (SDL_GameControllerUpdate first) and integrates.
  void update(double dt_s) noexcept override;
  /// Integrates the hand for `axes` over dt_s and publishes it (what update() does with the
  /// controller's axes; tests call it directly).
  void apply(const GamepadAxes& axes, double dt_s) noexcept;

  /// The opened controller's name, or "" when none is open.
  const std::string& controller_name() const noexcept { return name_; }
  const char* fault_message() const noexcept override;

 private:
  bool open_first() noexcept;
  void close() noexcept;

  GamepadMapping m_;
  ViewFrame view_;
  void* controller_ = nullptr;  // SDL_GameController*
  std::int32_t instance_ = -1;
  std::string name_;
  bool recentre_held_ = false;
};

}  // namespace sh
