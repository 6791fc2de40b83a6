// UTC times as ISO 8601 text: a known instant, and the current time in the same form.
#include "steadyhand/base/utc_time.hpp"

#include <gtest/gtest.h>

namespace sh {
namespace {

TEST(UtcTime, FormatsAKnownInstantAsIso8601) {
  EXPECT_EQ(utc_iso8601(0), "1970-01-01T00:00:00Z");
  EXPECT_EQ(utc_iso8601(1797267733), "2026-12-14T17:02:13Z");
}

TEST(UtcTime, NowHasTheSameForm) {
  const std::string now = utc_now_iso8601();
  ASSERT_EQ(now.size(), 20U);
  EXPECT_EQ(now[4], '-');
  EXPECT_EQ(now[10], 'T');
  EXPECT_EQ(now[19], 'Z');
}

}  // namespace
}  // namespace sh
