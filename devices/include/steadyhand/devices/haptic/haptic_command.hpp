#pragma once
/// The commands the game loop sends to the haptic thread. The session commands (Pause, Resume,
/// SetMethod) are applied at the start of the next tick, through TickInput::command, so a
/// recording replays them at the same tick; Stop ends the loop at that tick boundary.
#include "steadyhand/constraints/method.hpp"
#include "steadyhand/engine/session.hpp"

#include <cstdint>

namespace sh {

enum class HapticCommandKind : std::uint8_t {
  Pause = 1,      ///< CommandKind::Pause
  Resume = 2,     ///< CommandKind::Resume
  SetMethod = 3,  ///< CommandKind::SetMethod with `method`
  Stop = 4,       ///< end the haptic loop (the device is then stopped)
};

struct HapticCommand {
  HapticCommandKind kind = HapticCommandKind::Pause;
  Method method = Method::DFC6;  ///< for SetMethod

  static HapticCommand pause() noexcept { return {HapticCommandKind::Pause, Method::DFC6}; }
  static HapticCommand resume() noexcept { return {HapticCommandKind::Resume, Method::DFC6}; }
  static HapticCommand set_method(Method m) noexcept { return {HapticCommandKind::SetMethod, m}; }
  static HapticCommand stop() noexcept { return {HapticCommandKind::Stop, Method::DFC6}; }
};

/// The session command a haptic command carries (CommandKind::None for Stop).
inline Command to_session_command(const HapticCommand& c) noexcept {
  switch (c.kind) {
    case HapticCommandKind::Pause:
      return {CommandKind::Pause, Method::DFC6};
    case HapticCommandKind::Resume:
      return {CommandKind::Resume, Method::DFC6};
    case HapticCommandKind::SetMethod:
      return {CommandKind::SetMethod, c.method};
    case HapticCommandKind::Stop:
      break;
  }
  return {};
}

}  // namespace sh
