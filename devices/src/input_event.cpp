#include "steadyhand/devices/input_event.hpp"

#include <SDL.h>

namespace sh {

namespace {

InputKey key_of(SDL_Keycode k) noexcept {
  switch (k) {
    case SDLK_r:
      return InputKey::R;
    case SDLK_LEFT:
      return InputKey::Left;
    case SDLK_RIGHT:
      return InputKey::Right;
    case SDLK_UP:
      return InputKey::Up;
    case SDLK_DOWN:
      return InputKey::Down;
    case SDLK_PAGEUP:
      return InputKey::PageUp;
    case SDLK_PAGEDOWN:
      return InputKey::PageDown;
    case SDLK_LSHIFT:
    case SDLK_RSHIFT:
      return InputKey::Shift;
    default:
      return InputKey::Other;
  }
}

}  // namespace

InputEvent to_input_event(const SDL_Event& e) noexcept {
  InputEvent out;
  switch (e.type) {
    case SDL_MOUSEMOTION:
      out.kind = InputEventKind::MouseMotion;
      out.dx = e.motion.xrel;
      out.dy = e.motion.yrel;
      out.left = (e.motion.state & SDL_BUTTON_LMASK) != 0;
      out.right = (e.motion.state & SDL_BUTTON_RMASK) != 0;
      break;
    case SDL_MOUSEBUTTONDOWN:
    case SDL_MOUSEBUTTONUP:
      out.kind = InputEventKind::MouseButton;
      out.button = e.button.button;
      out.down = e.type == SDL_MOUSEBUTTONDOWN;
      break;
    case SDL_MOUSEWHEEL:
      out.kind = InputEventKind::MouseWheel;
      out.wheel = e.wheel.direction == SDL_MOUSEWHEEL_FLIPPED ? -e.wheel.y : e.wheel.y;
      break;
    case SDL_KEYDOWN:
    case SDL_KEYUP:
      out.kind = InputEventKind::Key;
      out.key = key_of(e.key.keysym.sym);
      out.down = e.type == SDL_KEYDOWN;
      out.shift = (e.key.keysym.mod & KMOD_SHIFT) != 0;
      break;
    case SDL_CONTROLLERDEVICEADDED:
      out.kind = InputEventKind::ControllerAdded;
      out.which = e.cdevice.which;
      break;
    case SDL_CONTROLLERDEVICEREMOVED:
      out.kind = InputEventKind::ControllerRemoved;
      out.which = e.cdevice.which;
      break;
    default:
      break;
  }
  return out;
}

}  // namespace sh
