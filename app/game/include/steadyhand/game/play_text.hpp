#pragma once
/// The game's text, apart from the window: the HUD's status word, the menu, the countdown banner
/// and the results screen. Pure functions of what they show, so they are tested without GL.
#include "steadyhand/engine/metrics.hpp"
#include "steadyhand/game/game_flow.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace sh {

/// The word under the title: "PAUSED", "MENU", "GET READY", or "" (the session's phase shows).
std::string hud_status(GameState state, bool paused);

/// What the menu shows.
struct MenuText {
  int pathway = 1;           ///< the selected built-in pathway's number
  std::string pathway_name;  ///< its name (or the --pathway file's)
  std::string method;        ///< the method's name, or "blind"
  std::string device;        ///< the device's registry name
  std::string message;       ///< why the last run could not start; "" for none
};

/// The menu panel: pathway, method and device with their keys, the start/help/quit line, and the
/// message as "! …" when there is one.
std::vector<std::string> menu_lines(const MenuText& m);

/// The countdown's big number: the whole seconds left, rounded up, never below 1.
std::string countdown_banner(double left_s);

/// What the results screen shows of a finished run.
struct ResultsText {
  bool completed = false;  ///< reached the far end (else: timed out)
  Metrics metrics;
  std::string method;  ///< as the HUD may show it (GameFlow::shown_method)
  std::string device;
  bool recorded = true;   ///< the run was recorded (not --no-record)
  std::string recording;  ///< the recording's path, or why it failed
};

/// "Completed in 12.34 s" or "Timed out".
std::string results_title(const ResultsText& r);
/// The results panel: method, device, the metrics, the recording, the keys.
std::vector<std::string> results_lines(const ResultsText& r);

/// The HUD line's value for the haptic thread's missed deadlines: "3 deadlines".
std::string missed_deadlines_text(std::uint64_t missed);

}  // namespace sh
