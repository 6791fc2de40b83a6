// The game's stepped mode (--ticks-per-frame) runs the haptic thread's own tick: for the same device
// samples and commands it records the same ticks, zeroes the same wrenches and sends the device the
// same forces as the 1 kHz thread.
#include "steadyhand/devices/haptic/haptic_thread.hpp"
#include "steadyhand/game/play_stepped.hpp"

#include "devices/haptic/haptic_test_support.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

namespace sh {
namespace {

using test::haptic_config;
using test::is_zero;
using test::TestDevice;

constexpr std::uint64_t kTicks = 400;
// What only a timed tick can have: the thread's ticks with one of these are not compared.
constexpr std::uint32_t kTimingReasons = kWatchdogOverrun | kWatchdogMissedDeadline | kWatchdogRecovery;

// A device timeout at ticks 120–125 and a NaN pose at ticks 200–202.
void inject_faults(TestDevice& d) {
  d.fault_from = 120;
  d.fault_to = 126;
  d.nan_from = 200;
  d.nan_to = 203;
}

bool same_bits(const Pose& a, const Pose& b) {
  return std::memcmp(a.p.data(), b.p.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(a.q.coeffs().data(), b.q.coeffs().data(), sizeof(double) * 4) == 0;
}

struct ThreadRun {
  std::unique_ptr<TestDevice> device;
  std::vector<HapticTickRecord> records;
};

// The haptic thread with a pause posted for tick 0 and a resume for tick 1, until the device has
// had kTicks + 1 exchanges (the last sends tick kTicks - 1's wrench).
ThreadRun run_thread() {
  auto session = std::make_unique<Session>(haptic_config());
  ThreadRun r;
  r.device = std::make_unique<TestDevice>(*session);
  inject_faults(*r.device);
  auto sink = std::make_unique<test::RecordCollector>();
  HapticSettings hs;
  hs.sink = sink.get();
  hs.period_ns = 2'000'000;  // room for a loaded test machine: fewer ticks lost to missed deadlines
  HapticThread thread(std::move(session), *r.device, hs);
  EXPECT_TRUE(thread.post(HapticCommand::pause()));
  EXPECT_TRUE(thread.post(HapticCommand::resume()));
  thread.start();
  const auto t0 = std::chrono::steady_clock::now();
  while (r.device->calls() < kTicks + 1 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  thread.stop();
  r.records = sink->records();
  return r;
}

TEST(SteppedPlay, RecordsTheSameTicksAsTheHapticThreadForTheSameSamplesAndCommands) {
  const ThreadRun threaded = run_thread();
  ASSERT_GE(threaded.records.size(), kTicks);

  // The stepped mode: one tick with the pause, then frames of 50 ticks with the resume first.
  Session session(haptic_config());
  TestDevice device(session);
  inject_faults(device);
  HapticTick tick(session, device);
  std::vector<HapticTickRecord> stepped;
  const auto keep = [&](const HapticTickRecord& r) { stepped.push_back(r); };
  Command pending{CommandKind::Pause, Method::DFC6};
  ASSERT_EQ(run_stepped_frame(tick, 1, pending, keep), 1);
  EXPECT_EQ(pending.kind, CommandKind::None);  // taken by that tick
  pending.kind = CommandKind::Resume;
  while (stepped.size() < kTicks) ASSERT_EQ(run_stepped_frame(tick, 50, pending, keep), 50);

  std::uint64_t compared = 0, pushing = 0;
  for (std::size_t k = 0; k < kTicks; ++k) {
    const HapticTickRecord& t = threaded.records[k];
    const HapticTickRecord& s = stepped[k];
    ASSERT_EQ(s.replay.tick, k);
    ASSERT_EQ(t.replay.tick, k);
    ASSERT_TRUE(same_bits(t.replay.input.pose, s.replay.input.pose)) << k;
    ASSERT_EQ(t.replay.input.command.kind, s.replay.input.command.kind) << k;
    ASSERT_EQ(t.replay.state_hash, s.replay.state_hash) << k;
    // The stepped ticks are untimed: only the faults zero them, as they do the thread's.
    ASSERT_EQ(s.watchdog & kTimingReasons, 0u) << k;
    ASSERT_EQ(t.watchdog & ~kTimingReasons, s.watchdog) << k;
    if (t.watchdog & kTimingReasons) continue;
    ++compared;
    ASSERT_EQ(t.rendered.force, s.rendered.force) << k;
    ASSERT_EQ(t.rendered.torque, s.rendered.torque) << k;
    // The wrench of tick k is what exchange k + 1 sends.
    ASSERT_EQ(threaded.device->received(k + 1).force, device.received(k + 1).force) << k;
    ASSERT_EQ(threaded.device->received(k + 1).torque, device.received(k + 1).torque) << k;
    if (!is_zero(s.rendered)) ++pushing;
  }
  EXPECT_EQ(stepped[0].replay.input.command.kind, CommandKind::Pause);
  EXPECT_EQ(stepped[1].replay.input.command.kind, CommandKind::Resume);
  for (std::size_t k = 120; k < 126; ++k) EXPECT_TRUE(stepped[k].watchdog & kWatchdogDeviceFault) << k;
  for (std::size_t k = 200; k < 203; ++k) EXPECT_TRUE(stepped[k].watchdog & kWatchdogNonFinite) << k;
  // Most ticks were compared, and the constraint pushed on most of them.
  EXPECT_GE(compared, kTicks * 3 / 4);
  EXPECT_GE(pushing, compared / 2);
}

TEST(SteppedPlay, AFrameOnAFinishedSessionRunsNoTickAndKeepsThePendingCommand) {
  SessionConfig cfg = haptic_config();
  cfg.rules.timeout_s = 0.05;  // times out after 50 ticks
  Session session(cfg);
  TestDevice device(session);
  HapticTick tick(session, device);
  Command pending;
  int ran = 0;
  const auto count = [&](const HapticTickRecord&) { ++ran; };
  EXPECT_LT(run_stepped_frame(tick, 1000, pending, count), 1000);
  ASSERT_TRUE(session.finished());
  const int before = ran;
  pending.kind = CommandKind::Pause;
  EXPECT_EQ(run_stepped_frame(tick, 10, pending, count), 0);
  EXPECT_EQ(ran, before);
  EXPECT_EQ(pending.kind, CommandKind::Pause);
}

}  // namespace
}  // namespace sh
