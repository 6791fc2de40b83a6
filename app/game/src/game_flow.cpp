#include "steadyhand/game/game_flow.hpp"

#include "steadyhand/engine/rng.hpp"

#include <cmath>
#include <stdexcept>

namespace sh {

const char* game_state_name(GameState s) noexcept {
  switch (s) {
    case GameState::Menu: return "menu";
    case GameState::Countdown: return "countdown";
    case GameState::Running: return "running";
    case GameState::Results: return "results";
    case GameState::Quit: return "quit";
  }
  return "?";
}

GameFlow::GameFlow(const GameFlowSettings& s, const GameSelection& initial) : s_(s), sel_(initial) {
  if (!(s.countdown_s >= 0) || !std::isfinite(s.countdown_s)) throw std::invalid_argument("countdown: must be >= 0 s");
  if (s.pathway_count < 1) throw std::invalid_argument("pathway_count: must be >= 1");
  if (s.device_count < 1) throw std::invalid_argument("device_count: must be >= 1");
  if (sel_.pathway < 1 || sel_.pathway > s.pathway_count) sel_.pathway = 1;
  if (sel_.device < 0 || sel_.device >= s.device_count) sel_.device = 0;
  run_method_ = sel_.method;
}

std::string GameFlow::shown_method() const {
  return sel_.blind ? "blind" : std::string(method_name(run_method_));
}

Effect GameFlow::begin_countdown() {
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

Effect GameFlow::handle(Action a) {
  if (a == Action::Quit) {
    state_ = GameState::Quit;
    return Effect::Quit;
  }
  if (a == Action::ToggleHelp) {
    help_ = !help_;
    return Effect::None;
  }
  const auto cycle = [](int v, int d, int n) { return ((v - 1 + d) % n + n) % n + 1; };
  const auto method_index = [](Method m) { return static_cast<int>(m); };
  switch (state_) {
    case GameState::Menu:
      switch (a) {
        case Action::Start: return begin_countdown();
        case Action::NextPathway: sel_.pathway = cycle(sel_.pathway, 1, s_.pathway_count); break;
        case Action::PrevPathway: sel_.pathway = cycle(sel_.pathway, -1, s_.pathway_count); break;
        case Action::NextMethod:
        case Action::PrevMethod: {
          const int n = static_cast<int>(kAllMethods.size());
          const int i = (method_index(sel_.method) + (a == Action::NextMethod ? 1 : n - 1)) % n;
          sel_.method = kAllMethods[static_cast<std::size_t>(i)];
          sel_.blind = false;
          break;
        }
        case Action::ToggleBlind: sel_.blind = !sel_.blind; break;
        case Action::NextDevice: sel_.device = (sel_.device + 1) % s_.device_count; break;
        case Action::PrevDevice: sel_.device = (sel_.device + s_.device_count - 1) % s_.device_count; break;
        default: break;
      }
      return Effect::None;
    case GameState::Countdown:
      if (a == Action::Menu) {
        state_ = GameState::Menu;
        return Effect::EndRun;
      }
      if (a == Action::Restart) return begin_countdown();
      return Effect::None;
    case GameState::Running:
      if (a == Action::TogglePause) {
        paused_ = !paused_;
        return paused_ ? Effect::Pause : Effect::Resume;
      }
      if (a == Action::Restart) return begin_countdown();
      if (a == Action::Menu) {
        paused_ = false;
        state_ = GameState::Menu;
        return Effect::EndRun;
      }
      return Effect::None;
    case GameState::Results:
      if (a == Action::Start || a == Action::Restart) return begin_countdown();
      if (a == Action::Menu) state_ = GameState::Menu;
      return Effect::None;
    case GameState::Quit: return Effect::None;
  }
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
