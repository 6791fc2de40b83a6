#include "steadyhand/engine/rng.hpp"

#include "support/simd_builds.hpp"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <set>
#include <vector>

namespace sh {
namespace {

// Every build of the batched functions.
constexpr std::array kBuilds{Rng::Build::Scalar, Rng::Build::Baseline, Rng::Build::Avx2, Rng::Build::Avx512};

// A batch finished while this file's statics are initialised, in no known order with the engine's
// own: the build is chosen on the spot (base/simd_build.hpp), not read from a load-time constant.
double finish_at_load() {
  const double u = 0.3, s = 0.25;
  double out = 0.0;
  Rng::polar_normals(&u, &s, &out, 1);
  return out;
}
const double kFinishedAtLoad = finish_at_load();

// Pinned against an independent Python implementation of SplitMix64 + xoshiro256**: any change
// to the generator (and so to every replay) fails here.
TEST(Rng, PinnedFirstOutputs) {
  Rng r0(0);
  const std::uint64_t e0[] = {0x99ec5f36cb75f2b4ull, 0xbf6e1f784956452aull, 0x1a5f849d4933e6e0ull,
                              0x6aa594f1262d2d2cull, 0xbba5ad4a1f842e59ull};
  for (std::uint64_t e : e0) EXPECT_EQ(r0.next_u64(), e);
  Rng r42(42);
  const std::uint64_t e42[] = {0x15780b2e0c2ec716ull, 0x6104d9866d113a7eull, 0xae17533239e499a1ull,
                               0xecb8ad4703b360a1ull, 0xfde6dc7fe2ec5e64ull};
  for (std::uint64_t e : e42) EXPECT_EQ(r42.next_u64(), e);
}

TEST(Rng, StateIsSplitMixOfSeed) {
  // The first SplitMix64 output for seed 0 is the published 0xe220a8397b1dcdaf.
  EXPECT_EQ(Rng(0).state()[0], 0xe220a8397b1dcdafull);
}

TEST(Rng, UniformIsTop53Bits) {
  Rng a(7), b(7);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.uniform(), static_cast<double>(b.next_u64() >> 11) * 0x1.0p-53);
}

TEST(Rng, UniformMeanVarianceRange) {
  Rng r(123);
  const int n = 200000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    s += u;
    s2 += u * u;
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 0.003);  // σ/√n ≈ 0.00065
  EXPECT_NEAR(var, 1.0 / 12.0, 0.001);
  for (int i = 0; i < 1000; ++i) {
    const double u = r.uniform(-3.0, 5.0);
    ASSERT_GE(u, -3.0);
    ASSERT_LT(u, 5.0);
  }
}

TEST(Rng, NormalMomentsAndTails) {
  Rng r(99);
  const int n = 200000;
  double s = 0, s2 = 0, s4 = 0;
  int beyond1 = 0, beyond2 = 0, beyond3 = 0;
  for (int i = 0; i < n; ++i) {
    const double g = r.normal();
    ASSERT_TRUE(std::isfinite(g));
    s += g;
    s2 += g * g;
    s4 += g * g * g * g;
    beyond1 += std::abs(g) > 1.0;
    beyond2 += std::abs(g) > 2.0;
    beyond3 += std::abs(g) > 3.0;
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(var, 1.0, 0.015);
  EXPECT_NEAR(s4 / n, 3.0, 0.1);  // kurtosis of a normal
  // Two-sided tail probabilities 0.3173, 0.0455, 0.0027.
  EXPECT_NEAR(beyond1 / double(n), 0.3173, 0.005);
  EXPECT_NEAR(beyond2 / double(n), 0.0455, 0.002);
  EXPECT_NEAR(beyond3 / double(n), 0.0027, 0.0005);
}

TEST(Rng, SameSeedSameStreamDifferentSeedDifferent) {
  Rng a(5), b(5), c(6);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    differs |= x != c.normal();
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(a.state(), b.state());
}

TEST(Rng, DeriveGivesDistinctChildren) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed = 0; seed < 20; ++seed)
    for (std::uint64_t stream = 0; stream < 50; ++stream) seen.insert(Rng::derive(seed, stream));
  EXPECT_EQ(seen.size(), 1000u);
  EXPECT_EQ(Rng::derive(3, 4), Rng::derive(3, 4));
  EXPECT_NE(Rng(Rng::derive(1, 0)).next_u64(), Rng(Rng::derive(1, 1)).next_u64());
}

// Draws as the walk makes them, then values that leave the batch's plain path, each at a different
// place in a batch; and the batch sizes to try, every one up to two batches and more.
struct FinishInputs {
  std::vector<double> u, s;
  std::vector<int> sizes;
};
FinishInputs finish_inputs() {
  FinishInputs in;
  auto& [u, s, sizes] = in;
  Rng r(99);
  for (int i = 0; i < 4000; ++i) {
    double a = 0.0, b = 0.0;
    r.polar_draw(&a, &b);
    u.push_back(a), s.push_back(b);
  }
  const double odd[] = {0.0,
                        -0.5,
                        1.0,
                        2.5,
                        0x1.0p-1074,
                        0x1.0p-1022,
                        std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        0x1.fffffffffffffp-1};
  for (std::size_t k = 0; k < std::size(odd); ++k) {
    u.push_back(0.25), s.push_back(odd[k]);
    for (std::size_t j = 0; j < k % 7; ++j) u.push_back(u[j]), s.push_back(s[j]);
  }
  sizes.push_back(static_cast<int>(u.size()));
  for (int n = 0; n <= 2 * Rng::kLanes + 1; ++n) sizes.push_back(n);
  return in;
}

TEST(Rng, BatchedFinishesHaveTheBitsOfOneAtATime) {
  const auto [u, s, sizes] = finish_inputs();
  EXPECT_EQ(std::bit_cast<std::uint64_t>(kFinishedAtLoad), std::bit_cast<std::uint64_t>(Rng::polar_normal(0.3, 0.25)));
  for (const int n : sizes) {
    // The build this CPU takes, and the scalar build, against one by one.
    for (const bool scalar : {false, true}) {
      std::vector<double> batch(static_cast<std::size_t>(n));
      if (scalar)
        Rng::polar_normals(Rng::Build::Scalar, u.data(), s.data(), batch.data(), n);
      else
        Rng::polar_normals(u.data(), s.data(), batch.data(), n);
      for (int i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        ASSERT_EQ(std::bit_cast<std::uint64_t>(batch[k]), std::bit_cast<std::uint64_t>(Rng::polar_normal(u[k], s[k])))
            << "n " << n << ", i " << i << ", s " << s[k] << " ("
            << Rng::build_name(scalar ? Rng::Build::Scalar : Rng::chosen_build()) << ")";
      }
    }
  }
}

// Each build beside Scalar (support/simd_builds.hpp), compared with it.
class RngBuild : public testing::TestWithParam<Rng::Build> {};

TEST_P(RngBuild, FinishesHaveTheScalarBuildsBits) {
  const Rng::Build b = GetParam();
  SH_SKIP_UNLESS_CPU_HAS(b);
  const auto [u, s, sizes] = finish_inputs();
  for (const int n : sizes) {
    std::vector<double> built(static_cast<std::size_t>(n)), scalar(static_cast<std::size_t>(n));
    Rng::polar_normals(b, u.data(), s.data(), built.data(), n);
    Rng::polar_normals(Rng::Build::Scalar, u.data(), s.data(), scalar.data(), n);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(built[k]), std::bit_cast<std::uint64_t>(scalar[k]))
          << Rng::build_name(b) << ", n " << n << ", i " << i << ", s " << s[k];
    }
  }
  // The build chosen for every kernel, as the walk calls it.
  const SimdBuildOverride chosen(b);
  std::vector<double> batch(u.size());
  Rng::polar_normals(u.data(), s.data(), batch.data(), static_cast<int>(u.size()));
  for (std::size_t k = 0; k < u.size(); ++k)
    ASSERT_EQ(std::bit_cast<std::uint64_t>(batch[k]), std::bit_cast<std::uint64_t>(Rng::polar_normal(u[k], s[k])));
}

TEST(Rng, TheWidestBuildIsChosenAndTheScalarAlwaysRuns) {
  EXPECT_TRUE(Rng::has_build(Rng::Build::Scalar));
  EXPECT_TRUE(Rng::has_build(Rng::chosen_build()));
  EXPECT_EQ(Rng::chosen_build(), widest_simd_build());
  for (const Rng::Build b : kBuilds) {
    if (Rng::has_build(b)) {
      EXPECT_LE(static_cast<int>(b), static_cast<int>(Rng::chosen_build())) << Rng::build_name(b);
    }
  }
  EXPECT_STREQ(Rng::build_name(Rng::Build::Avx512), "avx512");
}

TEST_P(RngBuild, DrawsSideBySideAreEachStreamsOwnDrawsInOrder) {
  // Every generator count across and around the vector widths, and draws per generator from none
  // to several: the values, their places, and each generator's state after, against polar_draw
  // (the scalar build's draws).
  const Rng::Build b = GetParam();
  SH_SKIP_UNLESS_CPU_HAS(b);
  for (int n = 0; n <= 19; ++n) {
    for (const int per : {0, 1, 3, 5}) {
      std::vector<Rng> side, alone;
      for (int i = 0; i < n; ++i) side.emplace_back(Rng::derive(7, static_cast<std::uint64_t>(i)));
      alone = side;
      const auto m = static_cast<std::size_t>(n * per);
      // Sentinels past the end: a draw written out of place would change them.
      std::vector<double> u(m + 8, -7.0), s(m + 8, -7.0);
      for (int round = 0; round < 3; ++round) {
        Rng::polar_draws(b, side.data(), n, per, u.data(), s.data());
        for (int i = 0; i < n; ++i)
          for (int c = 0; c < per; ++c) {
            double eu = 0.0, es = 0.0;
            alone[static_cast<std::size_t>(i)].polar_draw(&eu, &es);
            const auto k = static_cast<std::size_t>(c * n + i);
            ASSERT_EQ(std::bit_cast<std::uint64_t>(u[k]), std::bit_cast<std::uint64_t>(eu))
                << Rng::build_name(b) << " n " << n << " per " << per << " i " << i << " c " << c;
            ASSERT_EQ(std::bit_cast<std::uint64_t>(s[k]), std::bit_cast<std::uint64_t>(es));
          }
        for (int i = 0; i < n; ++i)
          ASSERT_EQ(side[static_cast<std::size_t>(i)].state(), alone[static_cast<std::size_t>(i)].state())
              << Rng::build_name(b) << " n " << n << " per " << per << " i " << i;
        for (std::size_t k = m; k < u.size(); ++k) ASSERT_EQ(u[k], -7.0) << Rng::build_name(b) << " n " << n;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SimdBuilds, RngBuild, test::kWiderSimdBuilds, test::SimdBuildParamName{});

TEST(DeterministicLog, MatchesStdLogClosely) {
  for (double x : {1e-300, 2.2e-16, 1e-5, 0.1, 0.5, 0.7071, 0.9999, 1.0, 1.5, 2.0, 10.0, 1e10, 1e300}) {
    EXPECT_NEAR(deterministic_log(x), std::log(x), 4e-16 * std::max(1.0, std::abs(std::log(x)))) << x;
  }
  EXPECT_EQ(deterministic_log(1.0), 0.0);
  EXPECT_TRUE(std::isnan(deterministic_log(-1.0)));
  EXPECT_TRUE(std::isinf(deterministic_log(0.0)));
  Rng r(1);
  for (int i = 0; i < 10000; ++i) {
    const double u = r.uniform() + 0x1.0p-53;
    EXPECT_NEAR(deterministic_log(u), std::log(u), 1e-15);
  }
}

}  // namespace
}  // namespace sh
