// `steadyhand replay --window` and `--from` through the real binary: the viewer under Xvfb with a
// scripted key sequence (it pauses, seeks and says where it stands), and the options that belong
// to the window or to --render refused elsewhere, in one line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "support/paths.hpp"

#include "support/run_binary.hpp"
#include "support/temp_dir.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace sh::test {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const std::string kGolden = std::string(sh::test::source_dir()) + "/replays/golden/handle-p4-DFC6.shreplay";

bool have_xvfb() { return shell("command -v xvfb-run").code == 0; }

// The golden recording's first half, as d/cut.shreplay: a cut-off file (its first 1000 ticks valid).
std::string cut_golden_in_half(const TempDir& d) {
  const std::string cut = d / "cut.shreplay";
  std::ifstream in(kGolden, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  return cut;
}

Output xvfb(const std::string& args) {
  return shell("xvfb-run -a -s '-screen 0 1280x720x24' " + std::string(sh::test::binary_path()) + " " + args);
}

// From tick 2999 (the last), paused at frame 1, 10 s back (the first tick), then Right twice: tick 2000.
TEST(ReplayWindowUnderXvfb, ScriptedKeysPauseAndSeekAndTheLastLineSaysWhere) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed (Debian package xvfb)";
  TempDir d;
  const std::string shot = d / "paused.png";
  const Output o = xvfb("replay " + kGolden + " --window --from 2999 --ticks-per-frame 40 --frames 6 --size 480x270" +
                        " --keys 1:Space,2:Down,3:Right,4:Right --screenshot " + shot);
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_THAT(o.text, HasSubstr("replay: SDL x11: OpenGL"));
  EXPECT_THAT(o.text, HasSubstr("replay: 6 frames; at tick 2000, paused at 1x; 1 re-simulations from the start;"));
  EXPECT_THAT(o.text, HasSubstr(", 0 differ\n"));
  EXPECT_TRUE(fs::exists(shot));
}

// A cut-off file: its valid part plays, then the error line and exit 2, as `replay` gives.
TEST(ReplayWindowUnderXvfb, ACutOffFilePlaysItsValidPartThenExits2) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed (Debian package xvfb)";
  TempDir d;
  const std::string cut = cut_golden_in_half(d);
  const Output o = xvfb("replay " + cut + " --window --from 990 --ticks-per-frame 10 --frames 2 --size 320x180");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_THAT(o.text, HasSubstr("the valid part of a cut-off or damaged file"));
  EXPECT_THAT(o.text, HasSubstr("steadyhand: error: " + cut + ": "));
  EXPECT_THAT(o.text, HasSubstr("; played the 1000 ticks before it\n"));
}

// A first tick past the end showed the last one as if it had been asked for: refused, in one line
// naming how long the recording (or a cut-off file's valid part) lasts, before a window opens.
TEST(ReplayWindowUnderXvfb, AFirstTickPastTheEndIsOneLineNamingTheDurationAndExit2) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed (Debian package xvfb)";
  TempDir d;
  const std::string cut = cut_golden_in_half(d);
  // The golden file: 3000 ticks of 1 ms.
  for (const auto& [args, message] :
       {std::pair{kGolden + " --from 3000",
                  "--from 3000: past the last tick (2999) of " + kGolden + ", which lasts 3 s (3000 ticks)"},
        std::pair{kGolden + " --from 999999",
                  "--from 999999: past the last tick (2999) of " + kGolden + ", which lasts 3 s (3000 ticks)"},
        std::pair{cut + " --from 1000",
                  "--from 1000: past the last tick (999) of " + cut + ", whose valid part lasts 1 s (1000 ticks)"}}) {
    const Output o = xvfb("replay " + args + " --window --ticks-per-frame 10 --frames 2 --size 320x180");
    EXPECT_EQ(o.code, 2) << args << "\n" << o.text;
    EXPECT_EQ(o.text, "steadyhand: error: " + message + "\n") << args;
  }
}

// Checked before the window opens: the same line with a display or without one.
TEST(ReplayCommand, ABadKeyListIsOneLineAndExit2) {
  for (const auto& [keys, message] :
       {std::pair{"3:NoSuchKey", "'3:NoSuchKey': not an SDL key name"}, std::pair{"x:Space", "'x:Space': the frame"},
        std::pair{"Space", "'Space': expected FRAME:KEY"},
        std::pair{"2:click@1.5", "'2:click@1.5': a click's place must be a fraction in [0, 1]"}}) {
    const Output o = run("replay " + kGolden + " --window --frames 1 --keys " + keys);
    EXPECT_EQ(o.code, 2) << o.text;
    EXPECT_THAT(o.text, HasSubstr(std::string("steadyhand: error: --keys: ") + message)) << o.text;
    EXPECT_EQ(std::count(o.text.begin(), o.text.end(), '\n'), 1) << o.text;
  }
}

TEST(ReplayCommand, WindowOptionsNeedTheWindowAndFromNeedsAView) {
  for (const auto& [args, message] :
       {std::pair{" --speed 2", "--speed: needs --window"}, std::pair{" --keys 1:Space", "--keys: needs --window"},
        std::pair{" --paused", "--paused: needs --window"},
        std::pair{" --from 10", "--from: needs --render or --window"},
        std::pair{" --window --json", "--window: plays the recording as recorded; --json is not for it"},
        std::pair{" --window --method UC", "--window: plays the recording as recorded; --method is not for it"}}) {
    const Output o = run("replay " + kGolden + args);
    EXPECT_EQ(o.code, 2) << args << "\n" << o.text;
    EXPECT_EQ(o.text, std::string("steadyhand: error: ") + message + "\n") << args;
  }
}

TEST(ReplayCommand, RenderFromAStartTickRendersOnlyFromThere) {
  TempDir d;
  const Output o =
      run("replay " + kGolden + " --render " + (d / "frames") + " --fps 2 --size 160x90 --from 1000 --until 3000");
  ASSERT_EQ(o.code, 0) << o.text;
  // Ticks 1000, 1500, 2000, 2500 (every 500 ticks from the first, up to --until).
  EXPECT_THAT(o.text, HasSubstr("rendered 4 frames"));
}

}  // namespace
}  // namespace sh::test
