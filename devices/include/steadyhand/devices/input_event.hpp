#pragma once
/// The input events the interactive devices understand, in our own terms, so that SDL types stay
/// out of the public headers: one function converts an SDL_Event. Pixels follow SDL (+x right,
/// +y down the screen); wheel notches are positive away from the user (SDL's "flipped" wheels are
/// un-flipped on the way in).
#include <cstdint>

union SDL_Event;  // <SDL.h> declares it as `typedef union SDL_Event {…} SDL_Event`

namespace sh {

enum class InputEventKind : std::uint8_t {
  None = 0,           ///< anything the devices ignore
  MouseMotion,        ///< dx, dy; left/right: buttons held during the motion
  MouseButton,        ///< button, down
  MouseWheel,         ///< wheel
  Key,                ///< key, down (repeats arrive as further downs)
  ControllerAdded,    ///< a game controller was plugged in (which: SDL device index)
  ControllerRemoved,  ///< a game controller went away (which: SDL instance id)
};

enum class InputKey : std::uint8_t { Other = 0, R, Left, Right, Up, Down, PageUp, PageDown, Shift };

struct InputEvent {
  InputEventKind kind = InputEventKind::None;
  double dx = 0.0;     ///< px, + right
  double dy = 0.0;     ///< px, + down
  bool left = false;   ///< MouseMotion: left button held
  bool right = false;  ///< MouseMotion: right button held
  int button = 0;      ///< MouseButton: 1 left, 2 middle, 3 right (SDL_BUTTON_*)
  bool down = false;   ///< MouseButton / Key: pressed (true) or released
  double wheel = 0.0;  ///< MouseWheel: notches, + away from the user
  InputKey key = InputKey::Other;
  bool shift = false;       ///< Key: a shift modifier was held
  std::int32_t which = -1;  ///< Controller*: SDL device index (added) or instance id (removed)
};

/// Converts an SDL event; events the devices do not use give kind None. noexcept, no allocation.
InputEvent to_input_event(const SDL_Event& e) noexcept;

}  // namespace sh
