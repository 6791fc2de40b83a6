// `steadyhand bench-loop`: runs the haptic thread and prints its statistics; bad options are
// one-line errors with exit code 2. (The timing targets are measured by running it, not here.)
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/run_binary.hpp"

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <string>

namespace {

using ::testing::HasSubstr;

using sh::test::Output;
using sh::test::run;

TEST(BenchLoopCommand, PrintsTheSchedulingAndTheTimingStatistics) {
  const Output o = run("bench-loop --seconds 0.5 --device handle-follower --method FC6 --load");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_THAT(o.text, HasSubstr("device handle-follower, FC6"));
  EXPECT_THAT(o.text, HasSubstr("load: "));
  EXPECT_THAT(o.text, ::testing::ContainsRegex("scheduling: (SCHED_FIFO priority 80|normal priority \\()"));
  for (const char* s : {"period    median", "lateness  median", "compute   median", "missed deadlines", "targets:"})
    EXPECT_THAT(o.text, HasSubstr(s));
}

TEST(BenchLoopCommand, BadOptionsAreOneLineErrorsWithExitTwo) {
  Output o = run("bench-loop --seconds 1 --device nope");
  EXPECT_EQ(o.code, 2);
  // One line naming the known devices (more are added as they are written).
  EXPECT_EQ(
      o.text.find("steadyhand: error: --device 'nope': unknown device (expected one of follower, handle-follower"), 0u)
      << o.text;
  EXPECT_EQ(o.text.find('\n'), o.text.size() - 1);
  o = run("bench-loop --seconds -1");
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.text, "steadyhand: error: --seconds: must be in (0, 3600] (s), not -1\n");
}

}  // namespace
