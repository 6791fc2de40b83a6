#pragma once
// What the game's window and the experiment's window set up alike: the sound and the renderer.
#include "steadyhand/game/buzzer.hpp"
#include "steadyhand/game/game_settings.hpp"
#include "steadyhand/render/renderer.hpp"
#include "steadyhand/render/window.hpp"

#include <memory>

namespace sh {

/// The sound. No audio device is not an error: says why, as "<prefix>: no sound: …".
std::unique_ptr<Buzzer> open_buzzer(const GameSettings& g, const char* prefix);

/// The renderer's options for this window: the settings' MSAA, or auto (4× on a GPU, none on
/// Mesa's software rasterisers).
render::RendererOptions renderer_options(const GameSettings& g, const render::Window& win);

}  // namespace sh
