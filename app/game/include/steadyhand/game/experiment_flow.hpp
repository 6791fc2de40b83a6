#pragma once
/// The experiment window's flow as a state machine, independent of the window: what one screen or
/// one run is doing, the operator's keys and their confirmations. The window (experiment_window.hpp)
/// feeds it keys and elapsed time and carries out the effects it returns.
///
/// The operator's keys:
///   Space     the participant: continue from a screen that waits
///   P         pause / resume the run (the wrench is zeroed while paused)
///   A         abort the current run (asks first)
///   S         skip the break (asks first)
///   Q / Esc   quit the session (asks first)
///   H / F1    the keys (this list)
/// A confirmation ("Abort this run?  Y / N") takes Y to confirm and N or Esc to cancel, and no other
/// key; while it is asked, a run is paused, and it resumes on cancel.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace sh {

/// A key as the experiment window sees it.
enum class OperatorKey : std::uint8_t { None, Space, Pause, Abort, Skip, Quit, Escape, Yes, No, Help };

/// OperatorKey of an SDL keycode (SDLK_*); None for the others.
OperatorKey operator_key_for(int keycode) noexcept;
/// The keys for the help overlay, one line each: "P          pause / resume the run".
std::vector<std::string> operator_help_lines();

enum class ExperimentState : std::uint8_t {
  Screen,        ///< a screen that waits for Space
  Break,         ///< a screen with a countdown (Continue when it ends)
  Countdown,     ///< the run's countdown
  Running,       ///< the run is stepped
  Paused,        ///< the run, paused by the operator
  ConfirmAbort,  ///< "Abort this run?"
  ConfirmSkip,   ///< "Skip the break?"
  ConfirmQuit,   ///< "Quit the session?"
  Ended,         ///< outcome() says how
};
const char* experiment_state_name(ExperimentState s) noexcept;

/// How a screen or a run ended.
enum class ExperimentOutcome : std::uint8_t { None, Continue, Skipped, Finished, Aborted, Quit };

/// What the window must do after a transition.
enum class ExperimentEffect : std::uint8_t {
  None,
  BeginRun,  ///< the countdown is over: start stepping the session
  Pause,     ///< send Command Pause (zero wrench, frozen simulation)
  Resume,    ///< send Command Resume
};

class ExperimentFlow {
 public:
  /// One row of the transition table: in state `from`, `key` runs `apply`.
  struct Transition {
    ExperimentState from;
    OperatorKey key;
    ExperimentEffect (ExperimentFlow::*apply)(OperatorKey);
  };
  /// The one transition table. A state and key without a row do nothing (ExperimentEffect::None).
  static std::span<const Transition> transitions() noexcept;

  /// A screen: countdown_s > 0 is a break that ends by itself after that long (skippable: the
  /// operator may skip it); 0 waits for Space.
  static ExperimentFlow screen(double countdown_s, bool skippable);
  /// A run, after a countdown of countdown_s (0: it begins with the first advance()).
  static ExperimentFlow run(double countdown_s);

  /// Runs the transition of (state(), key) from the table.
  ExperimentEffect handle(OperatorKey key);
  /// Advances the countdown (a break's, a run's) by dt seconds (≥ 0); frozen while a confirmation
  /// is asked.
  ExperimentEffect advance(double dt_s);
  /// The session reached the far end or timed out: Finished (a confirmation being asked is dropped).
  void session_finished();
  /// The window was closed: Quit, no question asked.
  void window_closed();

  ExperimentState state() const noexcept { return state_; }
  ExperimentOutcome outcome() const noexcept { return outcome_; }
  bool ended() const noexcept { return state_ == ExperimentState::Ended; }
  /// The run is being stepped and not paused (the interactive device gets the events).
  bool live() const noexcept { return state_ == ExperimentState::Running; }
  /// The run has begun (BeginRun was returned).
  bool begun() const noexcept { return begun_; }
  bool help_visible() const noexcept { return help_; }
  /// Seconds left in the countdown (0 outside it).
  double countdown_left() const noexcept { return countdown_; }
  /// A confirmation is asked: its question ("Abort this run?"), else "".
  std::string question() const;

 private:
  ExperimentFlow(ExperimentState s, double countdown_s, bool skippable);

  // The transitions (the table's `apply`).
  ExperimentEffect carry_on(OperatorKey);
  ExperimentEffect ask(OperatorKey key);
  ExperimentEffect toggle_pause(OperatorKey);
  ExperimentEffect confirm(OperatorKey);
  ExperimentEffect cancel(OperatorKey);
  ExperimentEffect toggle_help(OperatorKey);
  ExperimentEffect end(ExperimentOutcome o);

  ExperimentState state_;
  ExperimentState asked_from_ = ExperimentState::Screen;  // where a confirmation returns on cancel
  ExperimentOutcome outcome_ = ExperimentOutcome::None;
  double countdown_ = 0.0;
  bool skippable_ = false;
  bool begun_ = false;
  bool help_ = false;
};

}  // namespace sh
