// fmt: one double through a printf conversion, whatever the length.
#include "steadyhand/base/number_format.hpp"

#include <gtest/gtest.h>

#include <string>

namespace sh {
namespace {

TEST(Fmt, FormatsOneDoubleAsPrintfDoes) {
  EXPECT_EQ(fmt("%.2f mm", 1.234), "1.23 mm");
  EXPECT_EQ(fmt("%.1f %%", 12.25), "12.2 %");
  EXPECT_EQ(fmt("%.3g", 0.000123456), "0.000123");
}

TEST(Fmt, ALongResultIsNotCutOff) {
  const std::string s = fmt("%.100f", 1.0);
  EXPECT_EQ(s.size(), 102u);
  EXPECT_EQ(s.substr(0, 4), "1.00");
}

}  // namespace
}  // namespace sh
