#include "steadyhand/devices/gamepad_device.hpp"
#include "steadyhand/base/errors.hpp"

#include <SDL.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sh {

void validate(const GamepadMapping& m) {
  auto bad = [](const char* what, double v, const char* range) {
    throw InputError(std::string("gamepad mapping: ") + what + " must be in " + range + " (got " + std::to_string(v) +
                     ")");
  };
  if (!(m.dead_zone >= 0 && m.dead_zone <= 0.9)) bad("dead_zone", m.dead_zone, "[0, 0.9]");
  if (!(m.exponent >= 1 && m.exponent <= 4)) bad("exponent", m.exponent, "[1, 4]");
  if (!(m.max_speed_mm_s > 0 && std::isfinite(m.max_speed_mm_s))) bad("max_speed_mm_s", m.max_speed_mm_s, "(0, inf)");
  if (!(m.max_depth_speed_mm_s > 0 && std::isfinite(m.max_depth_speed_mm_s)))
    bad("max_depth_speed_mm_s", m.max_depth_speed_mm_s, "(0, inf)");
  if (!(m.max_tilt_rate_rad_s > 0 && std::isfinite(m.max_tilt_rate_rad_s)))
    bad("max_tilt_rate_rad_s", m.max_tilt_rate_rad_s, "(0, inf)");
  if (!(m.max_dt_s > 0 && std::isfinite(m.max_dt_s))) bad("max_dt_s", m.max_dt_s, "(0, inf)");
}

double gamepad_axis(std::int16_t raw) noexcept { return std::max(-1.0, static_cast<double>(raw) / 32767.0); }

double gamepad_shape(const GamepadMapping& m, double a) noexcept {
  if (!std::isfinite(a)) return 0.0;
  a = std::clamp(a, -1.0, 1.0);
  const double mag = std::abs(a);
  if (mag <= m.dead_zone) return 0.0;
  const double s = std::pow((mag - m.dead_zone) / (1.0 - m.dead_zone), m.exponent);
  return a < 0 ? -s : s;
}

HandTwist gamepad_twist(const GamepadMapping& m, const ViewFrame& view, const Quat& hand_q,
                        const GamepadAxes& a) noexcept {
  HandTwist t;
  t.v = m.max_speed_mm_s * (gamepad_shape(m, a.lx) * view.right - gamepad_shape(m, a.ly) * view.up) +
        m.max_depth_speed_mm_s * (gamepad_shape(m, a.rt) - gamepad_shape(m, a.lt)) * view.forward;
  Vec3 t1, t2;
  tilt_axes(hand_q, view, &t1, &t2);
  t.w = -m.max_tilt_rate_rad_s * (gamepad_shape(m, a.rx) * t1 + gamepad_shape(m, a.ry) * t2);
  return t;
}

GamepadDevice::GamepadDevice(const GamepadMapping& m, const ViewFrame& view, const Pose& home)
    : InteractiveDevice(home), m_((validate(m), m)), view_(view) {
  if (SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER) != 0)
    throw std::runtime_error(std::string("gamepad: SDL cannot initialise game controllers: ") + SDL_GetError());
  if (!open_first()) {
    const int joysticks = SDL_NumJoysticks();
    SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
    throw InputError("no game controller connected (SDL sees " + std::to_string(std::max(0, joysticks)) +
                     " joystick(s)): connect one and retry");
  }
}

GamepadDevice::~GamepadDevice() {
  close();
  SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
}

bool GamepadDevice::open_first() noexcept {
  const int n = SDL_NumJoysticks();
  for (int i = 0; i < n; ++i) {
    if (!SDL_IsGameController(i)) continue;
    SDL_GameController* c = SDL_GameControllerOpen(i);
    if (!c) continue;
    controller_ = c;
    instance_ = SDL_JoystickInstanceID(SDL_GameControllerGetJoystick(c));
    const char* nm = SDL_GameControllerName(c);
    name_ = nm ? nm : "game controller";
    return true;
  }
  return false;
}

void GamepadDevice::close() noexcept {
  if (controller_) SDL_GameControllerClose(static_cast<SDL_GameController*>(controller_));
  controller_ = nullptr;
  instance_ = -1;
  name_.clear();
}

DeviceCapabilities GamepadDevice::capabilities() const noexcept {
  return {.name = "gamepad", .input = InputKind::HandTarget};  // 6 DOF sensed, none actuated
}

const char* GamepadDevice::fault_message() const noexcept {
  return controller_ ? "" : "gamepad: the game controller was disconnected (plug one in to continue)";
}

void GamepadDevice::feed(const SDL_Event& e) noexcept { feed(to_input_event(e)); }

void GamepadDevice::feed(const InputEvent& e) noexcept {
  if (e.kind == InputEventKind::ControllerRemoved && e.which == instance_) {
    close();
    publish(hand(), 0, DeviceFault::Disconnected);
  } else if (e.kind == InputEventKind::ControllerAdded && !controller_) {
    if (open_first()) publish(hand(), 0);
  }
}

void GamepadDevice::update(double dt_s) noexcept {
  if (!controller_) return;
  SDL_GameControllerUpdate();
  auto* c = static_cast<SDL_GameController*>(controller_);
  if (!SDL_GameControllerGetAttached(c)) {
    close();
    publish(hand(), 0, DeviceFault::Disconnected);
    return;
  }
  GamepadAxes a;
  a.lx = gamepad_axis(SDL_GameControllerGetAxis(c, SDL_CONTROLLER_AXIS_LEFTX));
  a.ly = gamepad_axis(SDL_GameControllerGetAxis(c, SDL_CONTROLLER_AXIS_LEFTY));
  a.rx = gamepad_axis(SDL_GameControllerGetAxis(c, SDL_CONTROLLER_AXIS_RIGHTX));
  a.ry = gamepad_axis(SDL_GameControllerGetAxis(c, SDL_CONTROLLER_AXIS_RIGHTY));
  a.lt = gamepad_axis(SDL_GameControllerGetAxis(c, SDL_CONTROLLER_AXIS_TRIGGERLEFT));
  a.rt = gamepad_axis(SDL_GameControllerGetAxis(c, SDL_CONTROLLER_AXIS_TRIGGERRIGHT));
  a.recentre = SDL_GameControllerGetButton(c, SDL_CONTROLLER_BUTTON_Y) != 0;
  a.primary = SDL_GameControllerGetButton(c, SDL_CONTROLLER_BUTTON_A) != 0;
  apply(a, dt_s);
}

void GamepadDevice::apply(const GamepadAxes& axes, double dt_s) noexcept {
  const double dt = std::isfinite(dt_s) ? std::clamp(dt_s, 0.0, m_.max_dt_s) : 0.0;
  // Re-centre on the press, not while held (holding Y does not pin the hand).
  const bool press = axes.recentre && !recentre_held_;
  recentre_held_ = axes.recentre;
  const Pose next = press ? home() : integrate_hand(hand(), gamepad_twist(m_, view_, hand().q, axes), dt);
  publish(next, axes.primary ? 1U : 0U);
}

}  // namespace sh
