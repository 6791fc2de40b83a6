// SH_DEMAND's ProgramError names the function whose precondition broke, and is never an InputError.
#include "steadyhand/base/errors.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <type_traits>

namespace sh {
namespace {

using ::testing::HasSubstr;

int checked_count(int n) {
  SH_DEMAND(n >= 0, "n = " + std::to_string(n) + ": must be >= 0");
  return n;
}

struct Widget {
  explicit Widget(int n) { SH_DEMAND(n > 0, "no parts"); }
  void start(bool started) const { SH_DEMAND(!started, "already started"); }
};

namespace {
void in_an_unnamed_namespace() { SH_DEMAND(false, "always"); }
}  // namespace

template <class T>
void templated(T v) {
  SH_DEMAND(v != T{}, "a zero");
}

TEST(ProgramError, IsALogicErrorAndNotAnInputError) {
  static_assert(std::is_base_of_v<std::logic_error, ProgramError>);
  static_assert(!std::is_base_of_v<InputError, ProgramError>);
  static_assert(!std::is_base_of_v<ProgramError, InputError>);
  bool caught_as_input = false;
  try {
    checked_count(-1);
  } catch (const InputError&) {
    caught_as_input = true;
  } catch (const ProgramError&) {
  }
  EXPECT_FALSE(caught_as_input);
}

TEST(ProgramError, WhatIsTheFunctionThenTheMessage) {
  const ProgramError e("run_in_lockstep", "a run's session is not on the shared wire");
  EXPECT_STREQ(e.what(), "run_in_lockstep: a run's session is not on the shared wire");
  EXPECT_EQ(e.function(), "run_in_lockstep");
}

TEST(ProgramError, StaysOnOneLine) {
  const ProgramError e("f", "a\nb");
  EXPECT_STREQ(e.what(), "f: a\\nb");
}

TEST(SHDemand, PassesWhenTheConditionHolds) { EXPECT_EQ(checked_count(3), 3); }

TEST(SHDemand, NamesTheFreeFunction) {
  EXPECT_THAT([] { checked_count(-2); },
              ::testing::ThrowsMessage<ProgramError>(::testing::StrEq("checked_count: n = -2: must be >= 0")));
}

TEST(SHDemand, NamesTheClassAndTheMember) {
  EXPECT_THAT([] { Widget w(0); },
              ::testing::ThrowsMessage<ProgramError>(::testing::StrEq("Widget::Widget: no parts")));
  const Widget w(1);
  EXPECT_THAT([&] { w.start(true); },
              ::testing::ThrowsMessage<ProgramError>(::testing::StrEq("Widget::start: already started")));
}

TEST(SHDemand, NamesAFunctionInAnUnnamedNamespaceOrATemplate) {
  EXPECT_THAT([] { in_an_unnamed_namespace(); },
              ::testing::ThrowsMessage<ProgramError>(::testing::StrEq("in_an_unnamed_namespace: always")));
  EXPECT_THAT([] { templated(0); }, ::testing::ThrowsMessage<ProgramError>(::testing::StrEq("templated: a zero")));
}

TEST(SHDemand, KnowsTheFileAndLine) {
  try {
    checked_count(-1);
    FAIL() << "expected ProgramError";
  } catch (const ProgramError& e) {
    EXPECT_THAT(e.file(), HasSubstr("test_program_error.cpp"));
    EXPECT_GT(e.line(), 0u);
    EXPECT_EQ(e.function(), "checked_count");
  }
}

TEST(SHDemand, EvaluatesTheMessageOnlyWhenTheConditionFails) {
  int built = 0;
  const auto message = [&] {
    ++built;
    return std::string("m");
  };
  SH_DEMAND(true, message());
  EXPECT_EQ(built, 0);
  EXPECT_THROW(SH_DEMAND(false, message()), ProgramError);
  EXPECT_EQ(built, 1);
}

TEST(FunctionNameOf, ShortensTheCompilersSpelling) {
  EXPECT_EQ(function_name_of("sh::RealtimeStatus sh::HapticThread::start()"), "HapticThread::start");
  EXPECT_EQ(function_name_of("sh::HapticThread::HapticThread(std::unique_ptr<sh::Session>, sh::Device&)"),
            "HapticThread::HapticThread");
  EXPECT_EQ(function_name_of("const sh::SharedWire* sh::{anonymous}::checked_wire(const sh::SessionConfig&)"),
            "checked_wire");
  EXPECT_EQ(function_name_of("const SharedWire *sh::(anonymous namespace)::checked_wire(const SessionConfig &)"),
            "checked_wire");
  EXPECT_EQ(function_name_of("static std::size_t sh::detail::SpscSlots<T, 0>::checked(std::size_t) [with T = int]"),
            "SpscSlots::checked");
  EXPECT_EQ(function_name_of("sh::stats::Anova sh::stats::one_way_anova(const std::vector<std::vector<double> >&)"),
            "one_way_anova");
  EXPECT_EQ(function_name_of("sh::run_study_groups(int)::<lambda()>"), "run_study_groups");
  EXPECT_EQ(function_name_of("bool sh::Less::operator()(int, int) const"), "Less::operator()");
  EXPECT_EQ(function_name_of("main"), "main");
  EXPECT_EQ(function_name_of(""), "");
}

}  // namespace
}  // namespace sh
