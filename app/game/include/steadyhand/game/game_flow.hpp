#pragma once
/// The game's flow as a state machine, independent of the window: menu → countdown → run →
/// results → (restart) countdown …, with pause and help. The window feeds it actions (from
/// input_map.hpp) and elapsed time, and carries out the effects it returns.
#include "steadyhand/constraints/method.hpp"

#include <cstdint>
#include <span>
#include <string>

namespace sh {

enum class GameState : std::uint8_t { Menu, Countdown, Running, Results, Quit };
const char* game_state_name(GameState s) noexcept;

/// What the player asked for (a key, a button).
enum class Action : std::uint8_t {
  None,
  Start,    ///< menu/results: begin a run
  Restart,  ///< running/results: a fresh session with the same choices
  Menu,     ///< back to the menu
  Quit,
  TogglePause,  ///< running: pause (the wrench is zeroed) / resume
  ToggleHelp,
  NextPathway,
  PrevPathway,
  NextMethod,
  PrevMethod,
  ToggleBlind,  ///< the method is drawn at random and not shown (the paper's protocol)
  NextDevice,   ///< menu: the next input device
  PrevDevice,   ///< menu: the previous input device
};

/// What the game loop must do after a transition.
enum class Effect : std::uint8_t {
  None,
  NewSession,  ///< build a session from selection() and run_method(); show it, do not step it yet
  BeginRun,    ///< start stepping the session
  Pause,       ///< send Command Pause (zero wrench, frozen simulation)
  Resume,      ///< send Command Resume
  EndRun,      ///< stop stepping; show the results
  Quit,
};

struct GameSelection {
  int pathway = 1;  ///< 1..pathway_count
  Method method = Method::DFC6;
  bool blind = false;
  int device = 0;  ///< 0..device_count − 1: an index into the window's device list
};

struct GameFlowSettings {
  double countdown_s = 3.0;  ///< ≥ 0; 0 starts the run at once
  int pathway_count = 6;
  std::uint64_t seed = 1;  ///< draws the blind methods
  int device_count = 1;    ///< how many devices the menu cycles through
};

class GameFlow {
 public:
  /// One row of the transition table: in state `from`, `action` runs `apply`, which moves to the
  /// next state and returns what the game loop must do.
  struct Transition {
    GameState from;
    Action action;
    Effect (GameFlow::*apply)(Action);
  };
  /// The game's one transition table. Quit and ToggleHelp have a row in every state; a state and
  /// action without a row do nothing (Effect::None).
  static std::span<const Transition> transitions() noexcept;

  /// Throws ProgramError for a negative countdown or no pathways or devices.
  explicit GameFlow(const GameFlowSettings& s, const GameSelection& initial = {});

  /// Runs the transition of (state(), a) from the table.
  Effect handle(Action a);
  /// Advances the countdown by dt seconds (≥ 0).
  Effect advance(double dt_s);
  /// The session reached the far end or timed out.
  Effect session_finished();
  /// The run could not start (its device or its recording failed): back to the menu, the
  /// selection kept. Effect::EndRun when a run or countdown was on, else None.
  Effect abort_to_menu();

  GameState state() const noexcept { return state_; }
  bool paused() const noexcept { return paused_; }
  bool help_visible() const noexcept { return help_; }
  const GameSelection& selection() const noexcept { return sel_; }
  /// The method of the current run: selection().method, or the blind draw.
  Method run_method() const noexcept { return run_method_; }
  /// The method as the HUD may show it: its name, or "blind".
  std::string shown_method() const;
  /// Seconds left in the countdown (0 outside it).
  double countdown_left() const noexcept { return countdown_; }
  /// Runs begun so far.
  int runs() const noexcept { return runs_; }

 private:
  // The transitions (the table's `apply`).
  Effect quit(Action);
  Effect toggle_help(Action);
  Effect begin_countdown(Action);
  Effect select(Action a);
  Effect toggle_pause(Action);
  Effect leave_run(Action);
  Effect leave_results(Action);

  GameFlowSettings s_;
  GameSelection sel_;
  GameState state_ = GameState::Menu;
  Method run_method_ = Method::DFC6;
  bool menu_offers_dfc6c_ = false;  ///< opt-in: the initial selection was DFC6C
  double countdown_ = 0.0;
  bool paused_ = false;
  bool help_ = false;
  int runs_ = 0;
};

}  // namespace sh
