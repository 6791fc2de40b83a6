#pragma once
// The kernels' build tests (base/simd_build.hpp): each build beside Scalar, a test parameter,
// compared with the Scalar build's bits; a build this CPU lacks (or one compiled out by
// STEADYHAND_SCALAR_ONLY) is skipped and says so. Instantiate a suite with
//   INSTANTIATE_TEST_SUITE_P(SimdBuilds, Suite, test::kWiderSimdBuilds, test::SimdBuildParamName{});
// so that its tests are named SimdBuilds/Suite.Test/avx512 and so on.
#include "steadyhand/base/simd_build.hpp"

#include <gtest/gtest.h>

#include <string>

namespace sh::test {

inline const auto kWiderSimdBuilds = testing::Values(SimdBuild::Baseline, SimdBuild::Avx2, SimdBuild::Avx512);

struct SimdBuildParamName {
  std::string operator()(const testing::TestParamInfo<SimdBuild>& info) const { return simd_build_name(info.param); }
};

}  // namespace sh::test

// The first statement of a build test: skips a build this CPU cannot run.
#define SH_SKIP_UNLESS_CPU_HAS(build) \
  if (!::sh::has_simd_build(build))   \
  GTEST_SKIP() << "this CPU (or this STEADYHAND_SCALAR_ONLY build) has no " << ::sh::simd_build_name(build) << " build"
