// snapshot, play (headless and under Xvfb) and render_frames through the real binary and library.
#include "render_support.hpp"
#include "steadyhand/app/render/render_frames.hpp"
#include "steadyhand/engine/errors.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

namespace sh::render::test {
namespace {

using ::testing::HasSubstr;

TEST(SnapshotCommand, WritesAPngOfTheRequestedSize) {
  const std::string out = out_dir() + "/snap.png";
  std::filesystem::remove(out);
  const Output o = run_binary("snapshot --pathway 2 --tick 500 --size 320x200 --out " + out);
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_THAT(o.text, HasSubstr("helix"));
  const Image img = read_png(out);
  EXPECT_EQ(img.width, 320);
  EXPECT_EQ(img.height, 200);
}

TEST(SnapshotCommand, BadArgumentsAreOneLineErrorsAndWriteNothing) {
  const std::string out = out_dir() + "/bad.png";
  std::filesystem::remove(out);
  Output o = run_binary("snapshot --size 12x7000 --out " + out);
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.text, "steadyhand: error: --size '12x7000': expected WIDTHxHEIGHT in pixels, each 16..8192 (e.g. 1280x720)\n");
  o = run_binary("snapshot --size 640x480x --out " + out);
  EXPECT_EQ(o.code, 2);
  o = run_binary("snapshot --pathway 9 --out " + out);
  EXPECT_EQ(o.code, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  o = run_binary("snapshot --tick 10 --size 64x64 --out /nonexistent-dir/x.png");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.text, HasSubstr("/nonexistent-dir/x.png"));
  EXPECT_EQ(std::count(o.text.begin(), o.text.end(), '\n'), 1) << o.text;
}

TEST(BenchLoopRender, RendersFramesBesideTheHapticThreadAndReportsTheirRate) {
  const Output o = run_binary("bench-loop --seconds 1 --device scripted --render 320x180 --render-fps 30");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_THAT(o.text, HasSubstr("rendering 320x180 off-screen frames"));
  // Some frames were drawn (how many is the machine's business, not the test's).
  EXPECT_THAT(o.text, ::testing::ContainsRegex("renderer +[1-9][0-9]* frames 320x180 in [0-9.]+ s: [0-9.]+ fps achieved"));
  EXPECT_THAT(o.text, HasSubstr("missed deadlines"));
}

TEST(BenchLoopRender, BadRenderOptionsAreOneLineErrors) {
  Output o = run_binary("bench-loop --seconds 1 --render 320by180");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.text, HasSubstr("--render '320by180'"));
  EXPECT_EQ(o.text.find('\n'), o.text.size() - 1) << o.text;
  o = run_binary("bench-loop --seconds 1 --render 320x180 --render-fps 0");
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.text, "steadyhand: error: --render-fps 0: must be in (0, 1000]\n");
}

TEST(PlayCommand, WithoutADisplayItSaysSoAndRunsTheHeadlessDemo) {
  const std::string snap = out_dir() + "/play.png";
  std::filesystem::remove(snap);
  const Output o = run_binary("play --pathway 1 --size 320x180 --snapshot " + snap,
                              "env -u DISPLAY -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_EQ(o.text.rfind("play: no display (", 0), 0u) << o.text;
  EXPECT_THAT(o.text, HasSubstr("running the headless demo instead\n"));
  EXPECT_THAT(o.text, HasSubstr("completed after"));
  EXPECT_THAT(o.text, HasSubstr("mean separation"));
  EXPECT_THAT(o.text, HasSubstr("play: snapshot " + snap));
  EXPECT_EQ(read_png(snap).width, 320);
}

bool have_xvfb() { return run_shell("command -v xvfb-run").code == 0; }

// The game under Xvfb for a few seconds: it opens the window, runs, exits cleanly, and its last
// frame (read back from the back buffer) matches the reference like the off-screen images.
TEST(WindowUnderXvfb, GameRunsAndExitsCleanlyAndItsScreenshotMatches) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed (Debian package xvfb)";
  const std::string shot = out_dir() + "/window.png";
  std::filesystem::remove(shot);
  // Deterministic frames: 50 ticks a frame, 40 frames: the last frame shows tick 2000.
  const Output o = run_shell("xvfb-run -a -s '-screen 0 1280x720x24' " + std::string(STEADYHAND_BINARY) +
                             " play --autostart --countdown 0 --frames 40 --seconds 20 --ticks-per-frame 50"
                             " --size 480x270 --samples 4 --screenshot " + shot);
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_THAT(o.text, HasSubstr("play: SDL x11: OpenGL"));
  EXPECT_THAT(o.text, HasSubstr("play: 40 frames"));
  const Image img = read_png(shot);
  ASSERT_EQ(img.width, 480);
  const std::string err = check_reference("window_xvfb", img);
  EXPECT_TRUE(err.empty()) << err;
}

TEST(WindowUnderXvfb, SecondsOptionEndsTheGameOnItsOwn) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed (Debian package xvfb)";
  const Output o = run_shell("xvfb-run -a -s '-screen 0 1280x720x24' " + std::string(STEADYHAND_BINARY) +
                             " play --seconds 2 --size 320x180");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_THAT(o.text, HasSubstr("state menu"));
}

// libGL and libOSMesa both export gl*: the binary must link neither (both are loaded at run time,
// by SDL and by the off-screen context), or the direct GL calls may bind to a no-op dispatch.
TEST(GlLinking, BinaryLinksNeitherLibGLNorLibOSMesa) {
  const Output o = run_shell("ldd " + std::string(STEADYHAND_BINARY));
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_THAT(o.text, ::testing::Not(HasSubstr("libGL.so")));
  EXPECT_THAT(o.text, ::testing::Not(HasSubstr("libOSMesa")));
  EXPECT_THAT(o.text, ::testing::Not(HasSubstr("libGLX")));
}

TEST(RenderFrames, WritesNumberedFramesAndSaysWhetherAVideoWasMade) {
  const std::string dir = out_dir() + "/frames";
  std::filesystem::remove_all(dir);
  FramesOptions fo;
  fo.dir = dir;
  fo.width = 160;
  fo.height = 96;
  fo.samples = 1;
  const FramesResult r = render_frames(
      [](int k, Scene& s) {
        if (k == 3) return false;
        s = fixed_scene();
        s.ring.p.x() += 10.0 * k;
        return true;
      },
      fo);
  EXPECT_EQ(r.frames, 3);
  for (const char* f : {"frame_000000.png", "frame_000001.png", "frame_000002.png"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  EXPECT_FALSE(std::filesystem::exists(dir + "/frame_000003.png"));
  const Image a = read_png(dir + "/frame_000000.png"), b = read_png(dir + "/frame_000002.png");
  EXPECT_GT(compare_images(a, b, 0).pixels_over, 0u);  // the ring moved
  if (find_ffmpeg().empty())
    EXPECT_THAT(r.note, HasSubstr("ffmpeg not found"));
  else
    EXPECT_FALSE(r.video.empty()) << r.note;
  FramesOptions none;
  none.dir = "";
  EXPECT_THROW(render_frames([](int, Scene&) { return false; }, none), InputError);
}

}  // namespace
}  // namespace sh::render::test
