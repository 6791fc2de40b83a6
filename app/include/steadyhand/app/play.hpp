#pragma once
/// `steadyhand play`: the game in a window, or — where there is no display — the headless demo.
#include "steadyhand/app/commands.hpp"
#include "steadyhand/engine/follower.hpp"

#include <string>

namespace sh {

struct PlayOptions {
  SessionOptions session;       ///< the initial pathway, method, seed, parameters
  FollowerSettings follower;    ///< the scripted input (until the device layer is wired in)
  int width = 1280;             ///< window or snapshot size, pixels
  int height = 720;
  double seconds = 0.0;         ///< > 0: quit after this much wall time, s
  long frames = 0;              ///< > 0: quit after this many frames
  bool autostart = false;       ///< skip the menu
  double countdown_s = 3.0;
  /// > 0: step this many ticks per frame instead of real time (deterministic frames for tests).
  int ticks_per_frame = 0;
  std::string screenshot;       ///< window: write the last frame's back buffer here (PNG)
  bool headless = false;        ///< run the headless demo even with a display
  std::string snapshot = "/tmp/steadyhand-play.png";  ///< headless demo: the PNG it writes
  int samples = 0;  ///< MSAA samples; 0: auto (4 on a GPU, 1 on a software rasteriser)
};

/// The windowed game (SDL2 + OpenGL 3.3 core). Returns the exit code.
int play_window(const PlayOptions& opt);

/// The headless demo: the follower plays one round, a PNG snapshot (at mid-run) is written and
/// the metrics are printed. Returns the exit code.
int play_headless(const PlayOptions& opt);

}  // namespace sh
