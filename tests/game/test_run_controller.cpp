// The run machinery of the game's and the experiment's windows, without a window: a run built,
// begun, stepped (on the haptic thread or in stepped mode), ended and recorded.
#include "steadyhand/engine/session_options.hpp"
#include "steadyhand/game/run_controller.hpp"
#include "steadyhand/replays/driver.hpp"
#include "steadyhand/replays/reader.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

namespace sh {
namespace {

namespace fs = std::filesystem;

GameSettings no_realtime() {
  GameSettings g;
  g.haptic_fifo = false;
  g.haptic_lock_memory = false;
  return g;
}

SessionConfig pathway_2() {
  SessionOptions so;
  so.pathway = "2";
  return so.build();
}

std::string prepare_follower(RunController& rc) {
  return rc.prepare("follower", "DFC6", pathway_2, [](const SessionConfig& cfg) {
    DeviceOptions d;
    d.seed = cfg.seed;
    return d;
  });
}

TEST(RunController, SteppedModeRecordsEveryTickToTheExactPath) {
  const GameSettings g = no_realtime();
  RunController rc(g, 50, "test");
  ASSERT_EQ(prepare_follower(rc), "");
  const std::string path = (fs::temp_directory_path() / "sh-run-controller-stepped.shreplay").string();
  fs::remove(path);
  RunRecording rec;
  rec.path = path;
  rec.device_label = "follower";
  render::Scene scene;
  ASSERT_EQ(rc.begin(1, &rec, scene, 320, 180), "");
  EXPECT_TRUE(rc.stepping());
  EXPECT_FALSE(rc.threaded());
  for (int frame = 0; frame < 6; ++frame) EXPECT_FALSE(rc.step_frame());
  const ClosedRecording c = rc.end(1);
  ASSERT_TRUE(c.closed);
  EXPECT_EQ(c.error, "");
  EXPECT_EQ(c.summary.path, path);
  EXPECT_EQ(c.summary.ticks, 300u);
  EXPECT_EQ(rc.outcome().run.ticks, 300u);
  EXPECT_EQ(rc.outcome().counters.ticks, 0u);  // no haptic thread
  const ReplayOutcome r = replay_session(read_file_bytes(path), path);
  EXPECT_EQ(r.run.ticks, 300u);
  EXPECT_EQ(r.mismatches, 0u);
  fs::remove(path);
}

// A run ended twice (the results screen, then the next run or quit) is stopped and counted once.
TEST(RunController, AHapticThreadRunIsCountedOnceHoweverOftenItIsEnded) {
  const GameSettings g = no_realtime();
  RunController rc(g, 0, "test");
  ASSERT_EQ(prepare_follower(rc), "");
  render::Scene scene;
  ASSERT_EQ(rc.begin(1, nullptr, scene, 320, 180), "");
  EXPECT_TRUE(rc.threaded());
  EXPECT_FALSE(scene.wire.empty());  // the session as it starts, until the first snapshot
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  bool finished = true;
  rc.thread_frame(scene, {}, RunClock::now(), 320, 180, &finished);
  EXPECT_FALSE(finished);
  EXPECT_FALSE(rc.end(1).closed);  // nothing recorded
  const std::uint64_t ticks = rc.total_ticks();
  EXPECT_GT(ticks, 0u);
  EXPECT_EQ(rc.outcome().counters.ticks, ticks);
  EXPECT_EQ(rc.outcome().run.ticks, ticks);
  ASSERT_TRUE(rc.outcome().run.timing.has_value());
  EXPECT_GE(rc.outcome().run.timing->lateness_max_us, rc.outcome().run.timing->lateness_p99_us);
  rc.end(1);
  EXPECT_EQ(rc.total_ticks(), ticks);
}

TEST(RunController, ADeviceThatCannotBeBuiltIsOneLineAndLeavesNoRun) {
  const GameSettings g = no_realtime();
  RunController rc(g, 50, "test");
  const std::string why = rc.prepare("w5d", "DFC6", pathway_2, [](const SessionConfig&) {
    DeviceOptions d;
    d.w5d.address = "not an address";
    return d;
  });
  EXPECT_EQ(why.rfind("w5d: ", 0), 0u) << why;
  EXPECT_EQ(why.find('\n'), std::string::npos) << why;
  EXPECT_FALSE(rc.has_run());
}

}  // namespace
}  // namespace sh
