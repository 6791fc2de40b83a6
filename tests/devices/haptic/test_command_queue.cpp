// The haptic thread's command queue carries every command kind, with its method, in order.
#include "steadyhand/devices/haptic/haptic_command.hpp"
#include "steadyhand/devices/haptic/haptic_thread.hpp"

#include <gtest/gtest.h>

namespace sh {
namespace {

TEST(HapticCommandQueue, CarriesEveryCommandKindWithItsMethodInOrder) {
  SpscQueue<HapticCommand, HapticThread::kCommandCapacity> q;
  const HapticCommand sent[] = {HapticCommand::pause(), HapticCommand::set_method(Method::DFC3R),
                                HapticCommand::resume(), HapticCommand::set_method(Method::UC), HapticCommand::stop()};
  for (const HapticCommand& c : sent) ASSERT_TRUE(q.push(c));
  for (const HapticCommand& c : sent) {
    HapticCommand got = HapticCommand::stop();
    ASSERT_TRUE(q.pop(got));
    EXPECT_EQ(got.kind, c.kind);
    EXPECT_EQ(got.method, c.method);
    EXPECT_EQ(to_session_command(got).kind, to_session_command(c).kind);
  }
  HapticCommand none;
  EXPECT_FALSE(q.pop(none));
}

}  // namespace
}  // namespace sh
