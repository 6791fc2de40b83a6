// The watchdog: reasons, recovery hold-off, counters and a message naming the cause.
#include "steadyhand/devices/haptic/watchdog.hpp"

#include <gtest/gtest.h>

#include <string>

namespace sh {
namespace {

TEST(Watchdog, ANormalTickRenders) {
  Watchdog w(900'000, 1);
  WatchdogInput in;
  in.compute_ns = 100'000;
  EXPECT_EQ(w.check(in), 0u);
  EXPECT_EQ(w.status().zeroed_ticks, 0u);
  EXPECT_STREQ(w.status().message, "");
}

TEST(Watchdog, AnOverrunZeroesThatTickAndHoldsTheNextOnes) {
  Watchdog w(900'000, 2);
  WatchdogInput in;
  in.tick = 41;
  in.compute_ns = 3'100'000;
  in.missed_deadline = true;
  EXPECT_EQ(w.check(in), kWatchdogOverrun | kWatchdogMissedDeadline);
  EXPECT_EQ(std::string(w.status().message),
            "tick 41: wrench zeroed: overrun (compute 3100 us > 900 us), missed-deadline");
  in.compute_ns = 10'000;
  in.missed_deadline = false;
  in.tick = 42;
  EXPECT_EQ(w.check(in), kWatchdogRecovery);
  in.tick = 43;
  EXPECT_EQ(w.check(in), kWatchdogRecovery);
  in.tick = 44;
  EXPECT_EQ(w.check(in), 0u);
  EXPECT_EQ(w.status().overruns, 1u);
  EXPECT_EQ(w.status().missed_deadlines, 1u);
  EXPECT_EQ(w.status().zeroed_ticks, 3u);
  EXPECT_EQ(w.status().last_fault_tick, 43u);
  // The message keeps the cause, not the hold-off.
  EXPECT_NE(std::string(w.status().message).find("overrun"), std::string::npos);
}

TEST(Watchdog, DeviceFaultsAndNonFiniteValuesAreNamed) {
  Watchdog w(900'000, 1);
  WatchdogInput in;
  in.tick = 7;
  in.device_fault = DeviceFault::Nack;
  in.device_message = "W5D refused DATA_FC";
  EXPECT_EQ(w.check(in), kWatchdogDeviceFault);
  EXPECT_EQ(std::string(w.status().message), "tick 7: wrench zeroed: device-fault (nack: W5D refused DATA_FC)");
  EXPECT_EQ(w.status().last_device_fault, DeviceFault::Nack);
  in.device_fault = DeviceFault::None;
  in.non_finite = true;
  EXPECT_EQ(w.check(in), kWatchdogNonFinite);
  EXPECT_EQ(std::string(w.status().message), "tick 7: wrench zeroed: non-finite");
  EXPECT_EQ(w.status().device_faults, 1u);
  EXPECT_EQ(w.status().non_finite, 1u);
  // A device fault does not start a recovery hold-off.
  in.non_finite = false;
  EXPECT_EQ(w.check(in), 0u);
}

TEST(Watchdog, ATruncatedMessageStaysTerminated) {
  Watchdog w(1, 0);
  WatchdogInput in;
  in.compute_ns = 5;
  in.device_fault = DeviceFault::Timeout;
  const std::string longmsg(500, 'x');
  in.device_message = longmsg.c_str();
  w.check(in);
  EXPECT_EQ(std::string(w.status().message).size(), sizeof(w.status().message) - 1);
}

}  // namespace
}  // namespace sh
