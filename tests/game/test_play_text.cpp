// The game's text without a window: the HUD status, the menu, the countdown and the results screen.
#include "steadyhand/game/play_text.hpp"

#include <gtest/gtest.h>

namespace sh {
namespace {

TEST(PlayText, TheStatusWordSaysPausedBeforeAnythingElseAndNothingInARun) {
  EXPECT_EQ(hud_status(GameState::Running, true), "PAUSED");
  EXPECT_EQ(hud_status(GameState::Menu, false), "MENU");
  EXPECT_EQ(hud_status(GameState::Countdown, false), "GET READY");
  EXPECT_EQ(hud_status(GameState::Running, false), "");
  EXPECT_EQ(hud_status(GameState::Results, false), "");
}

TEST(PlayText, TheMenuShowsTheSelectionWithItsKeysAndTheMessageLast) {
  MenuText m;
  m.pathway = 3;
  m.pathway_name = "S-curve";
  m.method = "DFC6";
  m.device = "mouse";
  const std::vector<std::string> expect = {
      "pathway   <  3: S-curve  >   (Left/Right)", "method    <  DFC6  >   (Up/Down, B: blind)",
      "device    <  mouse  >   (D / S)", "", "Enter: start      H: help      Esc: quit"};
  EXPECT_EQ(menu_lines(m), expect);
  m.message = "gamepad: no gamepad connected";
  const std::vector<std::string> lines = menu_lines(m);
  ASSERT_EQ(lines.size(), expect.size() + 1);
  EXPECT_EQ(lines.back(), "! gamepad: no gamepad connected");
}

TEST(PlayText, TheCountdownShowsTheWholeSecondsLeftRoundedUpNeverZero) {
  EXPECT_EQ(countdown_banner(3.0), "3");
  EXPECT_EQ(countdown_banner(2.01), "3");
  EXPECT_EQ(countdown_banner(0.4), "1");
  EXPECT_EQ(countdown_banner(0.0), "1");
  EXPECT_EQ(countdown_banner(-1.0), "1");
}

TEST(PlayText, TheResultsShowTheTimeTheMetricsAndTheRecording) {
  ResultsText r;
  r.completed = true;
  r.metrics.completion_s = 12.345;
  r.metrics.traversal_ticks = 1000;
  r.metrics.contact_ticks = 125;
  r.metrics.separation_sum_mm = 420.0;
  r.metrics.power_sum_mW = -1500.0;
  r.metrics.energy_absorbed_mJ = 3.456;
  r.metrics.peak_force_N = 2.5;
  r.method = "blind";
  r.device = "scripted";
  r.recording = "/tmp/play-x.shreplay";
  EXPECT_EQ(results_title(r), "Completed in 12.35 s");
  const std::vector<std::string> expect = {"method            blind",
                                           "device            scripted",
                                           "mean separation   0.42 mm",
                                           "contact           12.5 %",
                                           "mean power        -1.500 mW",
                                           "energy absorbed   3.46 mJ",
                                           "peak force        2.50 N",
                                           "",
                                           "recorded  /tmp/play-x.shreplay",
                                           "",
                                           "R: again      M: menu      Esc: quit"};
  EXPECT_EQ(results_lines(r), expect);
  r.completed = false;
  r.recorded = false;
  EXPECT_EQ(results_title(r), "Timed out");
  EXPECT_EQ(results_lines(r)[8], "not recorded (--no-record)");
}

TEST(PlayText, TheMissedDeadlinesLineCountsThem) { EXPECT_EQ(missed_deadlines_text(3), "3 deadlines"); }

}  // namespace
}  // namespace sh
