// `steadyhand w5d-emulator` and `steadyhand w5d-probe` as processes, over UDP on loopback.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/run_binary.hpp"

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <string>

namespace {

using ::testing::HasSubstr;

std::string read_all(FILE* p) {
  std::string s;
  std::array<char, 4096> buf;
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) s.append(buf.data(), n);
  return s;
}

using sh::test::one_line_error;
using sh::test::Output;
using sh::test::run;

TEST(W5dCommands, TheProbeHomesAndTimesTheExchangeAgainstTheEmulator) {
  // The emulator on an ephemeral port, for 1.5 s; its first line names the port.
  FILE* emu = popen(
      (std::string(STEADYHAND_BINARY) + " w5d-emulator --port 0 --seconds 1.5 --home-failures 2 2>&1").c_str(), "r");
  ASSERT_NE(emu, nullptr);
  std::array<char, 256> line{};
  ASSERT_NE(std::fgets(line.data(), line.size(), emu), nullptr);
  const std::string first(line.data());
  ASSERT_THAT(first, HasSubstr("w5d-emulator: listening on 127.0.0.1:"));
  const std::string addr =
      first.substr(first.find("127.0.0.1:"), first.find(' ', first.find("127.0.0.1:")) - first.find("127.0.0.1:"));
  const Output probe = run("w5d-probe --w5d-address " + addr + " --seconds 0.5 --host-port 0 --budget-us 5000");
  const std::string rest = read_all(emu);
  const int status = pclose(emu);
  EXPECT_EQ(probe.code, 0) << probe.text;
  EXPECT_THAT(probe.text, HasSubstr("homing attempt 2 failed"));
  EXPECT_THAT(probe.text, HasSubstr("homed (attempt 3)"));
  EXPECT_THAT(probe.text, HasSubstr("500 exchanges"));
  EXPECT_THAT(probe.text, HasSubstr("round trip median"));
  EXPECT_EQ(WEXITSTATUS(status), 0) << rest;
  EXPECT_THAT(rest, HasSubstr("w5d-emulator: stopped"));
  EXPECT_THAT(rest, HasSubstr("3 HOME"));
}

TEST(W5dCommands, BadOptionsAreOneLineErrorsWithExitTwo) {
  EXPECT_EQ(run("w5d-probe --w5d-address 300.1.2.3 --seconds 1").text,
            "steadyhand: error: --w5d-address '300.1.2.3': not an IPv4 address (expected a.b.c.d or a.b.c.d:port)\n");
  EXPECT_TRUE(one_line_error(run("w5d-probe --w5d-address 127.0.0.1 --seconds 0"), "--seconds"));
  EXPECT_TRUE(one_line_error(run("w5d-emulator --bind nowhere --seconds 1"), "'nowhere'"));
  EXPECT_TRUE(one_line_error(run("w5d-emulator --drop-probability 2 --seconds 1"), "drop probability"));
}

}  // namespace
