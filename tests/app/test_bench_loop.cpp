// `steadyhand bench-loop`: runs the haptic thread and prints its statistics; bad options are
// one-line errors with exit code 2. (The timing targets are measured by running it, not here.)
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace {

using ::testing::HasSubstr;

struct Output {
  int code;
  std::string text;  // stdout and stderr together
};

Output run(const std::string& args) {
  const std::string cmd = std::string(STEADYHAND_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string s;
  std::array<char, 4096> buf;
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) s.append(buf.data(), n);
  const int status = pclose(p);
  return {WEXITSTATUS(status), s};
}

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
  EXPECT_EQ(o.text.find("steadyhand: error: --device 'nope': unknown device (expected one of follower, handle-follower"), 0u)
      << o.text;
  EXPECT_EQ(o.text.find('\n'), o.text.size() - 1);
  o = run("bench-loop --seconds -1");
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.text, "steadyhand: error: --seconds -1: must be a number of seconds in (0, 3600]\n");
}

}  // namespace
