// The game flow without a window: menu → countdown → run → results → restart, pause, help, blind.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/game/game_flow.hpp"

#include <gtest/gtest.h>

#include <set>
#include <utility>

namespace sh {
namespace {

GameFlow flow(double countdown = 3.0) { return GameFlow(GameFlowSettings{countdown, 6, 7}); }

TEST(GameFlow, StartsInTheMenuAndCountsDownIntoTheRun) {
  GameFlow f = flow();
  EXPECT_EQ(f.state(), GameState::Menu);
  EXPECT_EQ(f.handle(Action::Start), Effect::NewSession);
  EXPECT_EQ(f.state(), GameState::Countdown);
  EXPECT_DOUBLE_EQ(f.countdown_left(), 3.0);
  EXPECT_EQ(f.advance(1.0), Effect::None);
  EXPECT_EQ(f.advance(1.5), Effect::None);
  EXPECT_EQ(f.state(), GameState::Countdown);
  EXPECT_EQ(f.advance(0.6), Effect::BeginRun);
  EXPECT_EQ(f.state(), GameState::Running);
  EXPECT_EQ(f.countdown_left(), 0.0);
}

TEST(GameFlow, ZeroCountdownBeginsAtTheFirstAdvance) {
  GameFlow f = flow(0.0);
  f.handle(Action::Start);
  EXPECT_EQ(f.advance(0.0), Effect::BeginRun);
}

TEST(GameFlow, FinishedSessionShowsResultsAndRestartBeginsANewRun) {
  GameFlow f = flow(0.0);
  f.handle(Action::Start);
  f.advance(0.0);
  EXPECT_EQ(f.session_finished(), Effect::EndRun);
  EXPECT_EQ(f.state(), GameState::Results);
  EXPECT_EQ(f.session_finished(), Effect::None);  // only once
  EXPECT_EQ(f.handle(Action::Restart), Effect::NewSession);
  EXPECT_EQ(f.state(), GameState::Countdown);
  EXPECT_EQ(f.runs(), 2);
  f.advance(0.0);
  f.session_finished();
  EXPECT_EQ(f.handle(Action::Menu), Effect::None);
  EXPECT_EQ(f.state(), GameState::Menu);
}

TEST(GameFlow, PauseTogglesOnlyWhileRunningAndZeroesTheWrenchThroughTheSession) {
  GameFlow f = flow(0.0);
  EXPECT_EQ(f.handle(Action::TogglePause), Effect::None);  // menu: nothing to pause
  f.handle(Action::Start);
  EXPECT_EQ(f.handle(Action::TogglePause), Effect::None);  // countdown
  f.advance(0.0);
  EXPECT_EQ(f.handle(Action::TogglePause), Effect::Pause);
  EXPECT_TRUE(f.paused());
  EXPECT_EQ(f.handle(Action::TogglePause), Effect::Resume);
  EXPECT_FALSE(f.paused());
  f.handle(Action::TogglePause);
  EXPECT_EQ(f.handle(Action::Restart), Effect::NewSession);
  EXPECT_FALSE(f.paused());  // a new run is never paused
}

TEST(GameFlow, MenuCyclesPathwaysAndMethodsBothWays) {
  GameFlow f = flow();
  f.handle(Action::PrevPathway);
  EXPECT_EQ(f.selection().pathway, 6);
  f.handle(Action::NextPathway);
  f.handle(Action::NextPathway);
  EXPECT_EQ(f.selection().pathway, 2);
  EXPECT_EQ(f.selection().method, Method::DFC6);
  f.handle(Action::NextMethod);
  EXPECT_EQ(f.selection().method, Method::UC);
  f.handle(Action::PrevMethod);
  f.handle(Action::PrevMethod);
  EXPECT_EQ(f.selection().method, Method::FC6);
  // Not in a run.
  f.handle(Action::Start);
  f.handle(Action::NextPathway);
  EXPECT_EQ(f.selection().pathway, 2);
}

TEST(GameFlow, MenuOffersDfc6cOnlyWhenThePlayerStartedWithIt) {
  GameSelection dfc6c;
  dfc6c.method = Method::DFC6C;
  GameFlow f(GameFlowSettings{3.0, 6, 7}, dfc6c);
  f.handle(Action::NextMethod);
  EXPECT_EQ(f.selection().method, Method::UC);
  f.handle(Action::PrevMethod);
  EXPECT_EQ(f.selection().method, Method::DFC6C);
  f.handle(Action::PrevMethod);
  EXPECT_EQ(f.selection().method, Method::DFC6);
  f.handle(Action::Start);
  EXPECT_EQ(f.run_method(), Method::DFC6);
  // The blind draw keeps to the paper's five.
  GameFlow b(GameFlowSettings{0.0, 6, 7}, dfc6c);
  b.handle(Action::ToggleBlind);
  for (int i = 0; i < 50; ++i) {
    b.handle(i == 0 ? Action::Start : Action::Restart);
    EXPECT_NE(b.run_method(), Method::DFC6C);
  }
}

TEST(GameFlow, BlindDrawsAHiddenMethodReproduciblyFromTheSeed) {
  auto draws = [] {
    GameFlow f = flow(0.0);
    f.handle(Action::ToggleBlind);
    std::vector<Method> m;
    for (int i = 0; i < 20; ++i) {
      f.handle(i == 0 ? Action::Start : Action::Restart);
      EXPECT_EQ(f.shown_method(), "blind");
      m.push_back(f.run_method());
    }
    return m;
  };
  const auto a = draws(), b = draws();
  EXPECT_EQ(a, b);
  EXPECT_GE(std::set<Method>(a.begin(), a.end()).size(), 3u);
  GameFlow f = flow(0.0);
  f.handle(Action::NextMethod);
  f.handle(Action::Start);
  EXPECT_EQ(f.run_method(), Method::UC);
  EXPECT_EQ(f.shown_method(), "UC");
}

TEST(GameFlow, HelpTogglesAnywhereAndQuitEndsFromAnyState) {
  GameFlow f = flow(0.0);
  f.handle(Action::ToggleHelp);
  EXPECT_TRUE(f.help_visible());
  f.handle(Action::Start);
  f.advance(0.0);
  f.handle(Action::ToggleHelp);
  EXPECT_FALSE(f.help_visible());
  EXPECT_EQ(f.handle(Action::Quit), Effect::Quit);
  EXPECT_EQ(f.state(), GameState::Quit);
  EXPECT_EQ(f.handle(Action::Start), Effect::None);
}

TEST(GameFlow, BadSettingsAreRejected) {
  // The countdown is checked where it is given (game.countdown_s), the counts are the program's.
  EXPECT_THROW(GameFlow(GameFlowSettings{-1.0, 6, 1}), ProgramError);
  EXPECT_THROW(GameFlow(GameFlowSettings{1.0, 0, 1}), ProgramError);
  EXPECT_THROW(GameFlow(GameFlowSettings{1.0, 6, 1, 0}), ProgramError);
}

TEST(GameFlow, MenuCyclesDevicesBothWaysAndKeepsThemForTheRun) {
  GameSelection initial;
  initial.device = 2;
  GameFlow f(GameFlowSettings{0.0, 6, 7, 4}, initial);
  EXPECT_EQ(f.selection().device, 2);
  f.handle(Action::NextDevice);
  EXPECT_EQ(f.selection().device, 3);
  f.handle(Action::NextDevice);
  EXPECT_EQ(f.selection().device, 0);
  f.handle(Action::PrevDevice);
  EXPECT_EQ(f.selection().device, 3);
  f.handle(Action::Start);
  f.handle(Action::NextDevice);  // not during a run
  EXPECT_EQ(f.selection().device, 3);
  // An out-of-range initial device falls back to the first.
  initial.device = 9;
  EXPECT_EQ(GameFlow(GameFlowSettings{0.0, 6, 7, 4}, initial).selection().device, 0);
}

TEST(GameFlow, AbortToMenuEndsACountdownOrRunAndKeepsTheSelection) {
  GameFlow f(GameFlowSettings{3.0, 6, 7, 3});
  f.handle(Action::NextPathway);
  f.handle(Action::NextDevice);
  EXPECT_EQ(f.abort_to_menu(), Effect::None);  // already in the menu
  f.handle(Action::Start);
  EXPECT_EQ(f.abort_to_menu(), Effect::EndRun);
  EXPECT_EQ(f.state(), GameState::Menu);
  EXPECT_EQ(f.countdown_left(), 0.0);
  EXPECT_EQ(f.selection().pathway, 2);
  EXPECT_EQ(f.selection().device, 1);
  f.handle(Action::Start);
  f.advance(5.0);
  f.handle(Action::TogglePause);
  EXPECT_EQ(f.abort_to_menu(), Effect::EndRun);
  EXPECT_FALSE(f.paused());
  EXPECT_EQ(f.handle(Action::Start), Effect::NewSession);
}

// A flow brought into state `s` by the player's actions.
GameFlow in_state(GameState s) {
  GameFlow f = flow(0.0);
  if (s == GameState::Menu) return f;
  if (s == GameState::Quit) {
    f.handle(Action::Quit);
    return f;
  }
  f.handle(Action::Start);
  if (s == GameState::Countdown) return f;
  f.advance(0.0);
  if (s == GameState::Results) f.session_finished();
  return f;
}

constexpr GameState kStates[] = {GameState::Menu, GameState::Countdown, GameState::Running, GameState::Results,
                                 GameState::Quit};

TEST(GameFlow, EachStateAndActionHasAtMostOneTransition) {
  std::set<std::pair<GameState, Action>> seen;
  for (const GameFlow::Transition& t : GameFlow::transitions())
    EXPECT_TRUE(seen.insert({t.from, t.action}).second)
        << game_state_name(t.from) << " action " << static_cast<int>(t.action) << " is listed twice";
  // Help and quit work everywhere.
  for (GameState s : kStates) {
    EXPECT_TRUE(seen.count({s, Action::Quit})) << game_state_name(s);
    EXPECT_TRUE(seen.count({s, Action::ToggleHelp})) << game_state_name(s);
  }
}

TEST(GameFlow, AnActionWithoutATransitionChangesNothing) {
  std::set<std::pair<GameState, Action>> listed;
  for (const GameFlow::Transition& t : GameFlow::transitions()) listed.insert({t.from, t.action});
  for (GameState s : kStates) {
    for (int i = 0; i <= static_cast<int>(Action::PrevDevice); ++i) {
      const Action a = static_cast<Action>(i);
      if (listed.count({s, a})) continue;
      GameFlow f = in_state(s);
      const GameSelection before = f.selection();
      EXPECT_EQ(f.handle(a), Effect::None) << game_state_name(s) << " action " << i;
      EXPECT_EQ(f.state(), s) << game_state_name(s) << " action " << i;
      EXPECT_EQ(f.selection().pathway, before.pathway);
      EXPECT_EQ(f.selection().method, before.method);
      EXPECT_EQ(f.selection().blind, before.blind);
      EXPECT_EQ(f.selection().device, before.device);
      EXPECT_FALSE(f.paused());
      EXPECT_FALSE(f.help_visible());
    }
  }
}

TEST(GameFlow, LeavingACountdownOrARunForTheMenuEndsItButLeavingTheResultsDoesNot) {
  GameFlow f = in_state(GameState::Countdown);
  EXPECT_EQ(f.handle(Action::Menu), Effect::EndRun);
  EXPECT_EQ(f.state(), GameState::Menu);
  f = in_state(GameState::Running);
  f.handle(Action::TogglePause);
  EXPECT_EQ(f.handle(Action::Menu), Effect::EndRun);
  EXPECT_EQ(f.state(), GameState::Menu);
  EXPECT_FALSE(f.paused());
  f = in_state(GameState::Results);
  EXPECT_EQ(f.handle(Action::Menu), Effect::None);
  EXPECT_EQ(f.state(), GameState::Menu);
}

}  // namespace
}  // namespace sh
