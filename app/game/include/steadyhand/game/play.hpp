#pragma once
/// `steadyhand play`: the game in a window, or — where there is no display — the headless demo.
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/session_options.hpp"
#include "steadyhand/game/game_settings.hpp"

#include <string>
#include <utility>
#include <vector>

namespace sh {

struct PlayOptions {
  /// The initial pathway, method and seed (the settings' [game] values, overridden by
  /// --pathway/--method/--seed), and --theta, --params, --assets.
  SessionOptions session;
  /// Everything else the settings file holds (window, device, recording, mappings, haptic),
  /// command-line overrides applied. Its pathway/method/seed equal `session`'s.
  GameSettings settings;
  FollowerSettings follower;  ///< devices "follower" and "handle-follower"
  double seconds = 0.0;       ///< > 0: quit after this much wall time, s
  long frames = 0;            ///< > 0: quit after this many frames
  bool autostart = false;     ///< skip the menu
  /// > 0: no haptic thread; the main thread steps this many ticks per frame, exchanging with the
  /// device itself (deterministic frames for tests with the follower or scripted devices).
  int ticks_per_frame = 0;
  std::string screenshot;                             ///< window: write the last frame's back buffer here (PNG)
  bool headless = false;                              ///< run the headless demo even with a display
  std::string snapshot = "/tmp/steadyhand-play.png";  ///< headless demo: the PNG it writes
};

/// The windowed game (SDL2 + OpenGL 3.3 core): each run's session on the 1 kHz haptic thread
/// with the selected device, recorded unless switched off. Returns the exit code.
int play_window(const PlayOptions& opt);

/// The headless demo: the scripted participant (settings.participant) plays one round as fast as
/// it can, the run is recorded (unless switched off), a PNG snapshot (at mid-run) is written and
/// the metrics are printed. Returns the exit code.
int play_headless(const PlayOptions& opt);

/// The settings a device's replay header records (mappings, participant, seed).
std::vector<std::pair<std::string, double>> play_device_settings(const PlayOptions& opt, const std::string& device,
                                                                 std::uint64_t device_seed);

}  // namespace sh
