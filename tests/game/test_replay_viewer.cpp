// The replay viewer: its transport (pause, seek, speed, the start tick, the end) without a
// display, its keys and help from one table; and the window itself under Xvfb, driven by SDL
// events pushed at given frames (game.experiment_window_xvfb runs the ReplayViewerUnderXvfb tests;
// elsewhere they skip, unless STEADYHAND_REQUIRE_DISPLAY is set).
#include "steadyhand/game/replay_viewer.hpp"

#include "steadyhand/render/image.hpp"
#include "steadyhand/render/window.hpp"
#include "steadyhand/replays/player.hpp"
#include "support/paths.hpp"

#include <SDL.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

namespace sh {
namespace {

TEST(ReplayTransport, PlaysAtItsSpeedAndStopsPausedAtTheEnd) {
  ReplayTransport t(9999, 0, 1000.0);
  EXPECT_FALSE(t.paused());
  t.advance(0.0165);  // 16.5 ticks: 16 shown, half a tick kept
  EXPECT_EQ(t.tick(), 16U);
  t.advance(0.0005);
  EXPECT_EQ(t.tick(), 17U);
  t.apply(ViewerAction::Faster);
  t.apply(ViewerAction::Faster);
  EXPECT_EQ(t.speed(), 4.0);
  t.advance(0.010);
  EXPECT_EQ(t.tick(), 57U);
  t.advance(100.0);
  EXPECT_EQ(t.tick(), 9999U);
  EXPECT_TRUE(t.paused());
  // Play at the end starts again from the first tick.
  t.apply(ViewerAction::TogglePause);
  EXPECT_EQ(t.tick(), 0U);
  EXPECT_FALSE(t.paused());
}

TEST(ReplayTransport, SeeksByKeyAndByFractionWithinTheRecording) {
  ReplayTransport t(59999, 20000, 1000.0, true);
  EXPECT_EQ(t.tick(), 20000U);
  EXPECT_TRUE(t.paused());
  t.advance(1.0);  // paused: stays
  EXPECT_EQ(t.tick(), 20000U);
  t.apply(ViewerAction::Forward);
  EXPECT_EQ(t.tick(), 21000U);
  t.apply(ViewerAction::BackMore);
  EXPECT_EQ(t.tick(), 11000U);
  t.apply(ViewerAction::TickForward);
  EXPECT_EQ(t.tick(), 11001U);
  t.apply(ViewerAction::BackMore);
  t.apply(ViewerAction::BackMore);
  EXPECT_EQ(t.tick(), 0U);
  t.apply(ViewerAction::End);
  EXPECT_EQ(t.tick(), 59999U);
  t.seek_fraction(0.5);
  EXPECT_EQ(t.tick(), 30000U);  // round(0.5 * 59999)
  t.seek_fraction(7.0);
  EXPECT_EQ(t.tick(), 59999U);
  t.seek_fraction(-1.0);
  EXPECT_EQ(t.tick(), 0U);
  t.apply(ViewerAction::Start);
  EXPECT_EQ(t.tick(), 0U);
  EXPECT_EQ(ReplayTransport(100, 500, 1000.0).tick(), 100U);  // --from past the end: the last tick
}

TEST(ReplayTransport, SpeedStaysWithinItsRange) {
  ReplayTransport t(1000, 0, 1000.0);
  for (int i = 0; i < 10; ++i) t.apply(ViewerAction::Slower);
  EXPECT_EQ(t.speed(), ReplayTransport::kMinSpeed);
  EXPECT_EQ(speed_text(t.speed()), "1/16x");
  for (int i = 0; i < 20; ++i) t.apply(ViewerAction::Faster);
  EXPECT_EQ(t.speed(), ReplayTransport::kMaxSpeed);
  EXPECT_EQ(speed_text(0.5), "0.5x");
  EXPECT_EQ(speed_text(2.0), "2x");
}

TEST(ReplayViewerKeys, EveryBindingIsOneKeyAndTheHelpListsEachAction) {
  std::map<int, int> seen;
  for (const ViewerKey& k : viewer_keys()) EXPECT_EQ(++seen[k.keycode], 1) << k.key_name;
  EXPECT_EQ(viewer_action_for_key(SDLK_SPACE), ViewerAction::TogglePause);
  EXPECT_EQ(viewer_action_for_key(SDLK_LEFTBRACKET), ViewerAction::Slower);
  EXPECT_EQ(viewer_action_for_key(SDLK_RIGHT), ViewerAction::Forward);
  EXPECT_EQ(viewer_action_for_key(SDLK_F12), ViewerAction::None);
  const std::vector<std::string> help = viewer_help_lines();
  bool pause = false, speed = false;
  for (const std::string& l : help) {
    pause = pause || (l.find("Space / K / P") == 0 && l.find("pause / play") != std::string::npos);
    speed = speed || l.find("[ / - / Keypad -") == 0;
  }
  EXPECT_TRUE(pause && speed) << help.front();
}

/// Skips without a display, unless the test must have one (under xvfb-run).
bool no_display() {
  std::string why;
  if (render::display_available(&why)) return false;
  if (std::getenv("STEADYHAND_REQUIRE_DISPLAY")) ADD_FAILURE() << "no display: " << why;
  return true;
}

const std::string kGolden = std::string(sh::test::source_dir()) + "/replays/golden/handle-p4-DFC6.shreplay";

ReplayViewerOptions small_viewer() {
  ReplayViewerOptions o;
  o.file = kGolden;
  o.settings.width = 640;
  o.settings.height = 360;
  o.settings.samples = 1;
  o.ticks_per_frame = 50;
  return o;
}

void press(SDL_Keycode key) {
  SDL_Event ev{};
  ev.type = SDL_KEYDOWN;
  ev.key.keysym.sym = key;
  SDL_PushEvent(&ev);
}

// The must-show: from a start tick, paused, then seeks by key and on the timeline; the
// tick after each is the one asked for, and its state is a straight replay's.
TEST(ReplayViewerUnderXvfb, PausedFromAStartTickThenSeeksByKeyAndByTheTimeline) {
  if (no_display()) GTEST_SKIP() << "no display";
  ReplayViewerOptions o = small_viewer();
  o.from = 2000;
  o.frames = 4;
  {
    ReplayViewer v(o);
    // Frame 0 shows tick 2000; Space at frame 1 pauses before it plays on.
    v.set_frame_hook([](long f) {
      if (f == 1) press(SDLK_SPACE);
    });
    const ReplayViewerResult r = v.run();
    EXPECT_EQ(r.tick, 2000U);
    EXPECT_TRUE(r.paused);
    EXPECT_EQ(r.restarts, 0U);
  }
  o.from = 0;
  o.frames = 6;
  // Plays two frames of 50 ticks (0, 50, 100), pauses at frame 3, a second on at frame 4 (1100),
  // then back by a click at a tenth of the timeline: a re-simulation from the first tick.
  o.keys = "3:Space,4:Right,5:click@0.1";
  ReplayViewer v(o);
  const ReplayViewerResult r = v.run();
  const ReplayPlayer p(kGolden);
  EXPECT_TRUE(r.paused);
  EXPECT_NEAR(static_cast<double>(r.tick), 0.1 * static_cast<double>(p.ticks() - 1), 0.01 * p.ticks());
  EXPECT_EQ(r.restarts, 1U);
  EXPECT_EQ(r.mismatches, 0U);
  EXPECT_GT(r.hash_checks, 0U);
}

TEST(ReplayViewerUnderXvfb, AScreenshotShowsTheTimelineAndSpeedKeysChangeThePlay) {
  if (no_display()) GTEST_SKIP() << "no display";
  const std::string shot = (std::filesystem::temp_directory_path() / "sh-replay-viewer.png").string();
  std::filesystem::remove(shot);
  ReplayViewerOptions o = small_viewer();
  o.frames = 5;
  o.screenshot = shot;
  o.keys = "1:],2:],3:[";  // 2x, 4x, then 2x: 100 + 200 + 100 + 100 ticks after the first frame
  ReplayViewer v(o);
  const ReplayViewerResult r = v.run();
  EXPECT_EQ(r.tick, 500U);
  EXPECT_EQ(r.speed, 2.0);
  EXPECT_FALSE(r.paused);
  const render::Image img = render::read_png(shot);
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 360);
  // The timeline's knob (the HUD's main text colour) where tick 500 is on the track: the layout at
  // 360 px scales by 0.6, the track runs from 16 * 0.6 px over the width less 32 * 0.6 px, its
  // middle 62 * 0.6 - 3 px above the bottom.
  const ReplayPlayer p(kGolden);
  const double k = 0.6, f = 500.0 / static_cast<double>(p.ticks() - 1);
  const int kx = static_cast<int>(16 * k + f * (640 - 32 * k)), ky = static_cast<int>(360 - 62 * k + 3 * k);
  const auto bright = [&img](int x, int y) {
    const unsigned char* px = &img.rgba[(static_cast<std::size_t>(y) * 640 + static_cast<std::size_t>(x)) * 4];
    return px[0] > 200 && px[1] > 200 && px[2] > 200;
  };
  int near_knob = 0;
  for (int x = kx - 4; x <= kx + 4; ++x) near_knob += bright(x, ky) ? 1 : 0;
  EXPECT_GE(near_knob, 5) << "at " << kx << ", " << ky;
}

// A drag along the timeline: pressed at a fifth of the track, moved to three fifths, released; the
// replay follows the mouse and stays where it was let go.
TEST(ReplayViewerUnderXvfb, ADragAlongTheTimelineSeeksWhereTheMouseIsLetGo) {
  if (no_display()) GTEST_SKIP() << "no display";
  ReplayViewerOptions o = small_viewer();
  o.paused = true;
  o.frames = 5;
  ReplayViewer v(o);
  // The track at 640 x 360 (the layout's scale 0.6): from x = 9.6 over 620.8 px, its middle at y = 324.6.
  const auto at = [](double f) { return static_cast<int>(std::lround(9.6 + f * 620.8)); };
  const int y = 325;
  v.set_frame_hook([&](long frame) {
    SDL_Event ev{};
    if (frame == 1) {
      ev.type = SDL_MOUSEBUTTONDOWN;
      ev.button.button = SDL_BUTTON_LEFT;
      ev.button.x = at(0.2), ev.button.y = y;
    } else if (frame == 2) {
      ev.type = SDL_MOUSEMOTION;
      ev.motion.x = at(0.6), ev.motion.y = y - 40;  // off the track: a drag keeps following
    } else if (frame == 3) {
      ev.type = SDL_MOUSEBUTTONUP;
      ev.button.button = SDL_BUTTON_LEFT;
      ev.button.x = at(0.6), ev.button.y = y - 40;
    } else if (frame == 4) {
      ev.type = SDL_MOUSEMOTION;  // released: moving on does not seek
      ev.motion.x = at(0.9), ev.motion.y = y;
    } else {
      return;
    }
    SDL_PushEvent(&ev);
  });
  const ReplayViewerResult r = v.run();
  const ReplayPlayer p(kGolden);
  EXPECT_NEAR(static_cast<double>(r.tick), 0.6 * static_cast<double>(p.ticks() - 1), 0.01 * p.ticks());
  EXPECT_TRUE(r.paused);
  EXPECT_EQ(r.restarts, 0U);
}

}  // namespace
}  // namespace sh
