#include "steadyhand/game/experiment_flow.hpp"

#include <SDL_keycode.h>

#include <algorithm>
#include <array>

namespace sh {

namespace {

struct OperatorBinding {
  int keycode;
  OperatorKey key;
};

// Y and N only mean something while a confirmation is asked; Esc cancels one, else it quits.
constexpr std::array<OperatorBinding, 11> kOperatorKeys = {{
    {SDLK_SPACE, OperatorKey::Space},
    {SDLK_p, OperatorKey::Pause},
    {SDLK_PAUSE, OperatorKey::Pause},
    {SDLK_a, OperatorKey::Abort},
    {SDLK_s, OperatorKey::Skip},
    {SDLK_q, OperatorKey::Quit},
    {SDLK_ESCAPE, OperatorKey::Escape},
    {SDLK_y, OperatorKey::Yes},
    {SDLK_n, OperatorKey::No},
    {SDLK_h, OperatorKey::Help},
    {SDLK_F1, OperatorKey::Help},
}};

}  // namespace

OperatorKey operator_key_for(int keycode) noexcept {
  for (const OperatorBinding& b : kOperatorKeys)
    if (b.keycode == keycode) return b.key;
  return OperatorKey::None;
}

std::vector<std::string> operator_help_lines() {
  return {"Space      continue (the participant)",
          "P          pause / resume the run (the force is zeroed)",
          "A          abort the current run (asks first)",
          "S          skip the break (asks first)",
          "Q / Esc    quit the session (asks first)",
          "Y / N      confirm / cancel (N or Esc)",
          "H / F1     these keys"};
}

const char* experiment_state_name(ExperimentState s) noexcept {
  switch (s) {
    case ExperimentState::Screen:
      return "screen";
    case ExperimentState::Break:
      return "break";
    case ExperimentState::Countdown:
      return "countdown";
    case ExperimentState::Running:
      return "running";
    case ExperimentState::Paused:
      return "paused";
    case ExperimentState::ConfirmAbort:
      return "confirm-abort";
    case ExperimentState::ConfirmSkip:
      return "confirm-skip";
    case ExperimentState::ConfirmQuit:
      return "confirm-quit";
    case ExperimentState::Ended:
      return "ended";
  }
  return "?";
}

ExperimentFlow::ExperimentFlow(ExperimentState s, double countdown_s, bool skippable)
    : state_(s), countdown_(std::max(countdown_s, 0.0)), skippable_(skippable) {}

ExperimentFlow ExperimentFlow::screen(double countdown_s, bool skippable) {
  if (countdown_s > 0) return {ExperimentState::Break, countdown_s, skippable};
  return {ExperimentState::Screen, 0.0, false};
}

ExperimentFlow ExperimentFlow::run(double countdown_s) { return {ExperimentState::Countdown, countdown_s, false}; }

std::span<const ExperimentFlow::Transition> ExperimentFlow::transitions() noexcept {
  using S = ExperimentState;
  using K = OperatorKey;
  using F = ExperimentFlow;
  static constexpr Transition kTable[] = {
      {S::Screen, K::Space, &F::carry_on},
      {S::Break, K::Skip, &F::ask},
      {S::Countdown, K::Abort, &F::ask},
      {S::Running, K::Abort, &F::ask},
      {S::Paused, K::Abort, &F::ask},
      {S::Running, K::Pause, &F::toggle_pause},
      {S::Paused, K::Pause, &F::toggle_pause},
      // Quit (Q or Esc) wherever no question is asked.
      {S::Screen, K::Quit, &F::ask},
      {S::Break, K::Quit, &F::ask},
      {S::Countdown, K::Quit, &F::ask},
      {S::Running, K::Quit, &F::ask},
      {S::Paused, K::Quit, &F::ask},
      {S::Screen, K::Escape, &F::ask},
      {S::Break, K::Escape, &F::ask},
      {S::Countdown, K::Escape, &F::ask},
      {S::Running, K::Escape, &F::ask},
      {S::Paused, K::Escape, &F::ask},
      // A question takes Y, N or Esc and nothing else.
      {S::ConfirmAbort, K::Yes, &F::confirm},
      {S::ConfirmSkip, K::Yes, &F::confirm},
      {S::ConfirmQuit, K::Yes, &F::confirm},
      {S::ConfirmAbort, K::No, &F::cancel},
      {S::ConfirmSkip, K::No, &F::cancel},
      {S::ConfirmQuit, K::No, &F::cancel},
      {S::ConfirmAbort, K::Escape, &F::cancel},
      {S::ConfirmSkip, K::Escape, &F::cancel},
      {S::ConfirmQuit, K::Escape, &F::cancel},
      // The keys, wherever no question is asked.
      {S::Screen, K::Help, &F::toggle_help},
      {S::Break, K::Help, &F::toggle_help},
      {S::Countdown, K::Help, &F::toggle_help},
      {S::Running, K::Help, &F::toggle_help},
      {S::Paused, K::Help, &F::toggle_help},
  };
  return kTable;
}

ExperimentEffect ExperimentFlow::handle(OperatorKey key) {
  for (const Transition& t : transitions())
    if (t.from == state_ && t.key == key) return (this->*t.apply)(key);
  return ExperimentEffect::None;
}

ExperimentEffect ExperimentFlow::advance(double dt_s) {
  if (state_ != ExperimentState::Break && state_ != ExperimentState::Countdown) return ExperimentEffect::None;
  countdown_ = std::max(countdown_ - std::max(dt_s, 0.0), 0.0);
  if (countdown_ > 0) return ExperimentEffect::None;
  if (state_ == ExperimentState::Break) return end(ExperimentOutcome::Continue);
  state_ = ExperimentState::Running;
  begun_ = true;
  return ExperimentEffect::BeginRun;
}

void ExperimentFlow::session_finished() {
  if (begun_ && !ended()) end(ExperimentOutcome::Finished);
}

void ExperimentFlow::window_closed() {
  if (!ended()) end(ExperimentOutcome::Quit);
}

std::string ExperimentFlow::question() const {
  switch (state_) {
    case ExperimentState::ConfirmAbort:
      return "Abort this run?";
    case ExperimentState::ConfirmSkip:
      return "Skip the break?";
    case ExperimentState::ConfirmQuit:
      return "Quit the session?";
    default:
      return "";
  }
}

ExperimentEffect ExperimentFlow::carry_on(OperatorKey) { return end(ExperimentOutcome::Continue); }

// A question: the state it was asked from is kept for the answer; a running run pauses meanwhile.
ExperimentEffect ExperimentFlow::ask(OperatorKey key) {
  if (key == OperatorKey::Skip && !skippable_) return ExperimentEffect::None;
  const bool was_running = state_ == ExperimentState::Running;
  asked_from_ = state_;
  help_ = false;
  if (key == OperatorKey::Abort)
    state_ = ExperimentState::ConfirmAbort;
  else if (key == OperatorKey::Skip)
    state_ = ExperimentState::ConfirmSkip;
  else
    state_ = ExperimentState::ConfirmQuit;
  return was_running ? ExperimentEffect::Pause : ExperimentEffect::None;
}

ExperimentEffect ExperimentFlow::toggle_pause(OperatorKey) {
  const bool pause = state_ == ExperimentState::Running;
  state_ = pause ? ExperimentState::Paused : ExperimentState::Running;
  return pause ? ExperimentEffect::Pause : ExperimentEffect::Resume;
}

ExperimentEffect ExperimentFlow::confirm(OperatorKey) {
  if (state_ == ExperimentState::ConfirmAbort) return end(ExperimentOutcome::Aborted);
  if (state_ == ExperimentState::ConfirmSkip) return end(ExperimentOutcome::Skipped);
  return end(ExperimentOutcome::Quit);
}

ExperimentEffect ExperimentFlow::cancel(OperatorKey) {
  state_ = asked_from_;
  return state_ == ExperimentState::Running ? ExperimentEffect::Resume : ExperimentEffect::None;
}

ExperimentEffect ExperimentFlow::toggle_help(OperatorKey) {
  help_ = !help_;
  return ExperimentEffect::None;
}

ExperimentEffect ExperimentFlow::end(ExperimentOutcome o) {
  state_ = ExperimentState::Ended;
  outcome_ = o;
  countdown_ = 0.0;
  return ExperimentEffect::None;
}

}  // namespace sh
