// The haptic loop's steady state allocates nothing (operator new and Bullet's allocator counted
// over every thread while the test's own thread only sleeps).
#include "steadyhand/devices/follower_device.hpp"
#include "steadyhand/devices/haptic/haptic_thread.hpp"

#include "haptic_test_support.hpp"
#include "support/alloc_counter.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace sh {
namespace {

void expect_no_allocation(InputKind kind) {
  auto s = std::make_unique<Session>(test::haptic_config(Method::DFC6, kind));
  std::unique_ptr<Device> d;
  if (kind == InputKind::HandTarget)
    d = std::make_unique<HandleFollowerDevice>(*s, FollowerSettings{}, 3);
  else
    d = std::make_unique<test::TestDevice>(*s);
  auto sink = std::make_unique<test::RecordCollector>();
  HapticSettings hs;
  hs.sink = sink.get();
  HapticThread h(std::move(s), *d, hs);
  h.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // past the first ticks
  const std::uint64_t before = h.snapshot().tick;
  test::start_counting_allocations();
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  const test::AllocationCount n = test::stop_counting_allocations();
  const std::uint64_t after = h.snapshot().tick;
  h.stop();
  EXPECT_GT(after - before, 200u);  // the loop really ran while counting
  EXPECT_EQ(n.operator_new, 0);
  EXPECT_EQ(n.bullet, 0);
}

TEST(HapticThreadAllocation, TheToolPoseLoopAllocatesNothing) { expect_no_allocation(InputKind::ToolPose); }
TEST(HapticThreadAllocation, TheSimulatedHandleLoopAllocatesNothing) { expect_no_allocation(InputKind::HandTarget); }

}  // namespace
}  // namespace sh
