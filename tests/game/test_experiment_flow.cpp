// The experiment window's flow without a window: screens, breaks, runs, the operator's keys and
// their confirmations.
#include "steadyhand/game/experiment_flow.hpp"

#include <SDL_keycode.h>
#include <gtest/gtest.h>

namespace sh {
namespace {

using K = OperatorKey;
using S = ExperimentState;
using E = ExperimentEffect;

ExperimentFlow running_run() {
  ExperimentFlow f = ExperimentFlow::run(0.0);
  EXPECT_EQ(f.advance(0.0), E::BeginRun);
  return f;
}

TEST(ExperimentFlow, AScreenWaitsForSpace) {
  ExperimentFlow f = ExperimentFlow::screen(0.0, false);
  EXPECT_EQ(f.state(), S::Screen);
  f.advance(100.0);
  f.handle(K::Abort);
  f.handle(K::Skip);
  EXPECT_EQ(f.state(), S::Screen);
  f.handle(K::Space);
  EXPECT_TRUE(f.ended());
  EXPECT_EQ(f.outcome(), ExperimentOutcome::Continue);
}

TEST(ExperimentFlow, ABreakContinuesWhenItsCountdownEnds) {
  ExperimentFlow f = ExperimentFlow::screen(2.0, true);
  EXPECT_EQ(f.state(), S::Break);
  f.handle(K::Space);
  f.advance(1.5);
  EXPECT_FALSE(f.ended());
  EXPECT_DOUBLE_EQ(f.countdown_left(), 0.5);
  f.advance(0.6);
  EXPECT_EQ(f.outcome(), ExperimentOutcome::Continue);
}

TEST(ExperimentFlow, SkippingABreakAsksFirst) {
  ExperimentFlow f = ExperimentFlow::screen(30.0, true);
  f.handle(K::Skip);
  EXPECT_EQ(f.state(), S::ConfirmSkip);
  EXPECT_EQ(f.question(), "Skip the break?");
  // The countdown waits for the answer.
  f.advance(100.0);
  EXPECT_EQ(f.state(), S::ConfirmSkip);
  f.handle(K::No);
  EXPECT_EQ(f.state(), S::Break);
  EXPECT_DOUBLE_EQ(f.countdown_left(), 30.0);
  f.handle(K::Skip);
  f.handle(K::Yes);
  EXPECT_EQ(f.outcome(), ExperimentOutcome::Skipped);
}

TEST(ExperimentFlow, ABreakThatIsNotSkippableIgnoresTheSkipKey) {
  ExperimentFlow f = ExperimentFlow::screen(30.0, false);
  f.handle(K::Skip);
  EXPECT_EQ(f.state(), S::Break);
}

TEST(ExperimentFlow, TheRunBeginsWhenItsCountdownEnds) {
  ExperimentFlow f = ExperimentFlow::run(3.0);
  EXPECT_EQ(f.state(), S::Countdown);
  EXPECT_EQ(f.advance(2.0), E::None);
  EXPECT_FALSE(f.begun());
  EXPECT_EQ(f.advance(1.0), E::BeginRun);
  EXPECT_EQ(f.state(), S::Running);
  EXPECT_TRUE(f.begun());
  EXPECT_TRUE(f.live());
  f.session_finished();
  EXPECT_EQ(f.outcome(), ExperimentOutcome::Finished);
}

TEST(ExperimentFlow, AbortAsksBeforeItAborts) {
  ExperimentFlow f = running_run();
  EXPECT_EQ(f.handle(K::Abort), E::Pause);
  EXPECT_EQ(f.state(), S::ConfirmAbort);
  EXPECT_EQ(f.question(), "Abort this run?");
  EXPECT_FALSE(f.ended());
  EXPECT_EQ(f.handle(K::Yes), E::None);
  EXPECT_EQ(f.outcome(), ExperimentOutcome::Aborted);
}

TEST(ExperimentFlow, CancellingAConfirmationResumesTheRun) {
  for (const K cancel : {K::No, K::Escape}) {
    ExperimentFlow f = running_run();
    EXPECT_EQ(f.handle(K::Abort), E::Pause);
    EXPECT_EQ(f.handle(cancel), E::Resume);
    EXPECT_EQ(f.state(), S::Running);
    EXPECT_FALSE(f.ended());
  }
}

TEST(ExperimentFlow, AConfirmationAskedWhilePausedStaysPausedOnCancel) {
  ExperimentFlow f = running_run();
  EXPECT_EQ(f.handle(K::Pause), E::Pause);
  EXPECT_EQ(f.state(), S::Paused);
  EXPECT_EQ(f.handle(K::Quit), E::None);
  EXPECT_EQ(f.handle(K::No), E::None);
  EXPECT_EQ(f.state(), S::Paused);
  EXPECT_EQ(f.handle(K::Pause), E::Resume);
  EXPECT_EQ(f.state(), S::Running);
}

TEST(ExperimentFlow, QuitDuringAConfirmationIsNotAQuit) {
  ExperimentFlow f = running_run();
  f.handle(K::Abort);
  EXPECT_EQ(f.handle(K::Quit), E::None);
  EXPECT_EQ(f.state(), S::ConfirmAbort);
  // Esc cancels the question rather than quitting.
  EXPECT_EQ(f.handle(K::Escape), E::Resume);
  EXPECT_EQ(f.state(), S::Running);
}

TEST(ExperimentFlow, EscapeAsksToQuitAndYesQuits) {
  ExperimentFlow f = ExperimentFlow::screen(0.0, false);
  f.handle(K::Escape);
  EXPECT_EQ(f.state(), S::ConfirmQuit);
  EXPECT_EQ(f.question(), "Quit the session?");
  f.handle(K::Space);
  EXPECT_EQ(f.state(), S::ConfirmQuit);
  f.handle(K::Yes);
  EXPECT_EQ(f.outcome(), ExperimentOutcome::Quit);
}

TEST(ExperimentFlow, AbortDuringTheCountdownEndsARunThatNeverBegan) {
  ExperimentFlow f = ExperimentFlow::run(3.0);
  EXPECT_EQ(f.handle(K::Abort), E::None);
  f.advance(5.0);
  EXPECT_EQ(f.state(), S::ConfirmAbort);
  f.handle(K::Yes);
  EXPECT_EQ(f.outcome(), ExperimentOutcome::Aborted);
  EXPECT_FALSE(f.begun());
}

TEST(ExperimentFlow, TheSessionFinishingDropsAQuestion) {
  ExperimentFlow f = running_run();
  f.handle(K::Quit);
  f.session_finished();
  EXPECT_EQ(f.outcome(), ExperimentOutcome::Finished);
}

TEST(ExperimentFlow, ClosingTheWindowQuitsWithoutAsking) {
  ExperimentFlow f = running_run();
  f.window_closed();
  EXPECT_EQ(f.outcome(), ExperimentOutcome::Quit);
}

TEST(ExperimentFlow, HelpTogglesButNotDuringAQuestion) {
  ExperimentFlow f = running_run();
  f.handle(K::Help);
  EXPECT_TRUE(f.help_visible());
  f.handle(K::Abort);
  EXPECT_FALSE(f.help_visible());
  f.handle(K::Help);
  EXPECT_FALSE(f.help_visible());
}

TEST(ExperimentFlow, TheTableHasOneRowPerStateAndKey) {
  // No two rows for one state and key: the table is a function.
  const auto rows = ExperimentFlow::transitions();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = i + 1; j < rows.size(); ++j)
      EXPECT_FALSE(rows[i].from == rows[j].from && rows[i].key == rows[j].key)
          << experiment_state_name(rows[i].from) << " " << int(rows[i].key);
}

TEST(OperatorKeys, TheDocumentedKeysMapToTheirActions) {
  EXPECT_EQ(operator_key_for(SDLK_p), K::Pause);
  EXPECT_EQ(operator_key_for(SDLK_a), K::Abort);
  EXPECT_EQ(operator_key_for(SDLK_s), K::Skip);
  EXPECT_EQ(operator_key_for(SDLK_q), K::Quit);
  EXPECT_EQ(operator_key_for(SDLK_ESCAPE), K::Escape);
  EXPECT_EQ(operator_key_for(SDLK_y), K::Yes);
  EXPECT_EQ(operator_key_for(SDLK_n), K::No);
  EXPECT_EQ(operator_key_for(SDLK_SPACE), K::Space);
  EXPECT_EQ(operator_key_for(SDLK_x), K::None);
  const std::vector<std::string> help = operator_help_lines();
  for (const char* k : {"P ", "A ", "S ", "Q / Esc", "Y / N"}) {
    bool found = false;
    for (const std::string& l : help) found = found || l.rfind(k, 0) == 0;
    EXPECT_TRUE(found) << k;
  }
}

}  // namespace
}  // namespace sh
