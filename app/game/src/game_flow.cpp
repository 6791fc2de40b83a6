#include "steadyhand/game/game_flow.hpp"
#include "steadyhand/base/errors.hpp"

#include "steadyhand/engine/rng.hpp"

#include <cmath>

namespace sh {

const char* game_state_name(GameState s) noexcept {
  switch (s) {
    case GameState::Menu:
      return "menu";
    case GameState::Countdown:
      return "countdown";
    case GameState::Running:
      return "running";
    case GameState::Results:
      return "results";
    case GameState::Quit:
      return "quit";
  }
  return "?";
}

GameFlow::GameFlow(const GameFlowSettings& s, const GameSelection& initial) : s_(s), sel_(initial) {
  // The countdown is checked where it is given (game.countdown_s); the counts are the program's.
  SH_DEMAND(s.countdown_s >= 0 && std::isfinite(s.countdown_s), "countdown: must be >= 0 s");
  SH_DEMAND(s.pathway_count >= 1, "pathway_count: must be >= 1");
  SH_DEMAND(s.device_count >= 1, "device_count: must be >= 1");
  if (sel_.pathway < 1 || sel_.pathway > s.pathway_count) sel_.pathway = 1;
  if (sel_.device < 0 || sel_.device >= s.device_count) sel_.device = 0;
  run_method_ = sel_.method;
  menu_offers_dfc6c_ = sel_.method == Method::DFC6C;
}

std::string GameFlow::shown_method() const { return sel_.blind ? "blind" : std::string(method_name(run_method_)); }

std::span<const GameFlow::Transition> GameFlow::transitions() noexcept {
  using S = GameState;
  using A = Action;
  using F = GameFlow;
  static constexpr Transition kTable[] = {
      {S::Menu, A::Start, &F::begin_countdown},
      {S::Menu, A::NextPathway, &F::select},
      {S::Menu, A::PrevPathway, &F::select},
      {S::Menu, A::NextMethod, &F::select},
      {S::Menu, A::PrevMethod, &F::select},
      {S::Menu, A::ToggleBlind, &F::select},
      {S::Menu, A::NextDevice, &F::select},
      {S::Menu, A::PrevDevice, &F::select},
      {S::Countdown, A::Restart, &F::begin_countdown},
      {S::Countdown, A::Menu, &F::leave_run},
      {S::Running, A::TogglePause, &F::toggle_pause},
      {S::Running, A::Restart, &F::begin_countdown},
      {S::Running, A::Menu, &F::leave_run},
      {S::Results, A::Start, &F::begin_countdown},
      {S::Results, A::Restart, &F::begin_countdown},
      {S::Results, A::Menu, &F::leave_results},
      // Help and quit, wherever the game is.
      {S::Menu, A::ToggleHelp, &F::toggle_help},
      {S::Countdown, A::ToggleHelp, &F::toggle_help},
      {S::Running, A::ToggleHelp, &F::toggle_help},
      {S::Results, A::ToggleHelp, &F::toggle_help},
      {S::Quit, A::ToggleHelp, &F::toggle_help},
      {S::Menu, A::Quit, &F::quit},
      {S::Countdown, A::Quit, &F::quit},
      {S::Running, A::Quit, &F::quit},
      {S::Results, A::Quit, &F::quit},
      {S::Quit, A::Quit, &F::quit},
  };
  return kTable;
}

Effect GameFlow::handle(Action a) {
  for (const Transition& t : transitions())
    if (t.from == state_ && t.action == a) return (this->*t.apply)(a);
  return Effect::None;
}

Effect GameFlow::quit(Action) {
  state_ = GameState::Quit;
  return Effect::Quit;
}

Effect GameFlow::toggle_help(Action) {
  help_ = !help_;
  return Effect::None;
}

Effect GameFlow::begin_countdown(Action) {
  // Blind: each run draws its method from its own stream of the seed.
  if (sel_.blind) {
    Rng rng(Rng::derive(s_.seed, 0xb11dULL + static_cast<std::uint64_t>(runs_)));
    run_method_ = kAllMethods[static_cast<std::size_t>(rng.next_u64() % kAllMethods.size())];
  } else {
    run_method_ = sel_.method;
  }
  ++runs_;
  paused_ = false;
  countdown_ = s_.countdown_s;
  state_ = GameState::Countdown;
  return Effect::NewSession;
}

Effect GameFlow::select(Action a) {
  const auto cycle = [](int v, int d, int n) { return ((v - 1 + d) % n + n) % n + 1; };
  switch (a) {
    case Action::NextPathway:
      sel_.pathway = cycle(sel_.pathway, 1, s_.pathway_count);
      break;
    case Action::PrevPathway:
      sel_.pathway = cycle(sel_.pathway, -1, s_.pathway_count);
      break;
    case Action::NextMethod:
    case Action::PrevMethod: {
      // The menu cycles through the paper's five; DFC6C too (last) when the player opted in by
      // starting with it (play --method DFC6C, game.method). The blind draw keeps to the five.
      const int n = static_cast<int>(menu_offers_dfc6c_ ? kEveryMethod.size() : kAllMethods.size());
      const int i = (static_cast<int>(sel_.method) + (a == Action::NextMethod ? 1 : n - 1)) % n;
      sel_.method = kEveryMethod[static_cast<std::size_t>(i)];
      sel_.blind = false;
      break;
    }
    case Action::ToggleBlind:
      sel_.blind = !sel_.blind;
      break;
    case Action::NextDevice:
      sel_.device = (sel_.device + 1) % s_.device_count;
      break;
    case Action::PrevDevice:
      sel_.device = (sel_.device + s_.device_count - 1) % s_.device_count;
      break;
    default:
      break;
  }
  return Effect::None;
}

Effect GameFlow::toggle_pause(Action) {
  paused_ = !paused_;
  return paused_ ? Effect::Pause : Effect::Resume;
}

// A countdown or a run left for the menu: the run ends (a countdown is never paused).
Effect GameFlow::leave_run(Action) {
  paused_ = false;
  state_ = GameState::Menu;
  return Effect::EndRun;
}

Effect GameFlow::leave_results(Action) {
  state_ = GameState::Menu;
  return Effect::None;
}

Effect GameFlow::advance(double dt_s) {
  if (state_ != GameState::Countdown || !(dt_s >= 0)) return Effect::None;
  countdown_ -= dt_s;
  if (countdown_ > 0) return Effect::None;
  countdown_ = 0;
  state_ = GameState::Running;
  return Effect::BeginRun;
}

Effect GameFlow::abort_to_menu() {
  const bool on = state_ == GameState::Countdown || state_ == GameState::Running;
  paused_ = false;
  countdown_ = 0;
  if (state_ != GameState::Quit) state_ = GameState::Menu;
  return on ? Effect::EndRun : Effect::None;
}

Effect GameFlow::session_finished() {
  if (state_ != GameState::Running) return Effect::None;
  paused_ = false;
  state_ = GameState::Results;
  return Effect::EndRun;
}

}  // namespace sh
