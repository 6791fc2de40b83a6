// The command line's three kinds of failure: the user's mistake (exit 2), what the system refused
// (exit 1) and a broken precondition of the program, an internal error never reported as the
// user's mistake (exit 70).
#include "steadyhand/base/errors.hpp"
#include "steadyhand/cli/cli.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/run_binary.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

namespace sh {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

struct Reported {
  int code;
  std::string text;
};

template <class E>
Reported report(const E& e) {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::tmpfile(), &std::fclose);
  const int code = report_failure(std::make_exception_ptr(e), f.get());
  std::rewind(f.get());
  std::string text;
  for (int c; (c = std::fgetc(f.get())) != EOF;) text += static_cast<char>(c);
  return {code, text};
}

void demand_nothing_negative(int n) { SH_DEMAND(n >= 0, "a negative count"); }

TEST(ExitCodes, AnInputErrorIsTheUsersMistakeWithExitCode2) {
  const Reported r = report(InputError::at_line("p.toml", 3, "tension: must be in [0, 1)"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.text, "steadyhand: error: p.toml:3: tension: must be in [0, 1)\n");
}

TEST(ExitCodes, AProgramErrorIsAnInternalErrorNeverExitCode2) {
  try {
    demand_nothing_negative(-1);
    FAIL() << "expected ProgramError";
  } catch (const ProgramError& e) {
    const Reported r = report(e);
    EXPECT_EQ(r.code, kExitInternalError);
    EXPECT_EQ(r.code, 70);
    EXPECT_NE(r.code, 2);
    EXPECT_THAT(r.text, StartsWith("steadyhand: internal error: demand_nothing_negative: a negative count"));
    EXPECT_THAT(r.text, Not(HasSubstr("steadyhand: error:")));
    EXPECT_EQ(std::count(r.text.begin(), r.text.end(), '\n'), 1) << r.text;
  }
}

TEST(ExitCodes, AnyLogicErrorIsAnInternalError) {
  const Reported r = report(std::out_of_range("vector::_M_range_check"));
  EXPECT_EQ(r.code, kExitInternalError);
  EXPECT_THAT(r.text, StartsWith("steadyhand: internal error: vector::_M_range_check"));
}

TEST(ExitCodes, WhatTheSystemRefusesIsAnErrorWithExitCode1) {
  const Reported r = report(std::runtime_error("no display: SDL_VIDEODRIVER is offscreen"));
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.text, "steadyhand: error: no display: SDL_VIDEODRIVER is offscreen\n");
}

TEST(ExitCodes, AnUnknownExceptionIsAnInternalError) {
  const Reported r = report(42);
  EXPECT_EQ(r.code, kExitInternalError);
  EXPECT_THAT(r.text, StartsWith("steadyhand: internal error:"));
}

TEST(ExitCodes, TheBinaryStillGivesExitCode2ForBadInput) {
  const test::Output o = test::run("run --method DFC9");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_THAT(o.text, StartsWith("steadyhand: error: --method 'DFC9': unknown method"));
}

}  // namespace
}  // namespace sh
