// The one choice of build (simd_build.hpp): the widest the CPU has unless a test overrides it,
// ready from any static initialiser, and named.
#include "steadyhand/base/simd_build.hpp"

#include <gtest/gtest.h>

namespace sh {
namespace {

// Asked while this file's statics are initialised, before main and in no known order with the
// libraries' own: it is constant-initialised, so the choice is made here and not read as garbage.
const SimdBuild kChosenAtLoad = chosen_simd_build();

TEST(SimdBuild, TheWidestIsChosenAndScalarAlwaysRuns) {
  EXPECT_TRUE(has_simd_build(SimdBuild::Scalar));
  EXPECT_EQ(kChosenAtLoad, widest_simd_build());
  EXPECT_EQ(chosen_simd_build(), widest_simd_build());
  EXPECT_TRUE(has_simd_build(chosen_simd_build()));
  for (const SimdBuild b : {SimdBuild::Scalar, SimdBuild::Baseline, SimdBuild::Avx2, SimdBuild::Avx512})
    EXPECT_EQ(has_simd_build(b), static_cast<int>(b) <= static_cast<int>(widest_simd_build())) << simd_build_name(b);
#if defined(STEADYHAND_SCALAR_ONLY)
  EXPECT_EQ(widest_simd_build(), SimdBuild::Scalar);
#endif
}

TEST(SimdBuild, AnOverrideLastsWhileItLives) {
  const SimdBuild before = chosen_simd_build();
  {
    const SimdBuildOverride scalar(SimdBuild::Scalar);
    EXPECT_EQ(chosen_simd_build(), SimdBuild::Scalar);
    {
      const SimdBuildOverride widest(widest_simd_build());
      EXPECT_EQ(chosen_simd_build(), widest_simd_build());
    }
    EXPECT_EQ(chosen_simd_build(), SimdBuild::Scalar);
  }
  EXPECT_EQ(chosen_simd_build(), before);
  if (!has_simd_build(SimdBuild::Avx512)) {
    // A build the CPU lacks is taken as Scalar.
    const SimdBuildOverride lacking(SimdBuild::Avx512);
    EXPECT_EQ(chosen_simd_build(), SimdBuild::Scalar);
  }
}

TEST(SimdBuild, Names) {
  EXPECT_STREQ(simd_build_name(SimdBuild::Scalar), "scalar");
  EXPECT_STREQ(simd_build_name(SimdBuild::Baseline), "baseline");
  EXPECT_STREQ(simd_build_name(SimdBuild::Avx2), "avx2");
  EXPECT_STREQ(simd_build_name(SimdBuild::Avx512), "avx512");
}

}  // namespace
}  // namespace sh
