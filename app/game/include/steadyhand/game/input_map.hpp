#pragma once
/// The keyboard shortcuts: one table gives both the key → action mapping and the help overlay's
/// lines, so the two never disagree.
#include "steadyhand/game/game_flow.hpp"

#include <span>
#include <string>
#include <vector>

namespace sh {

struct KeyBinding {
  int keycode;  ///< an SDL_Keycode (SDLK_*)
  Action action;
  const char* key_name;  ///< as the help overlay shows it
  const char* description;
};

/// Every binding, in help order.
std::span<const KeyBinding> key_bindings() noexcept;

/// The action bound to an SDL keycode (Action::None when unbound).
Action action_for_key(int keycode) noexcept;

/// One help line a binding group: "Esc / Q      quit".
std::vector<std::string> help_lines();

}  // namespace sh
