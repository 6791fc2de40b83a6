// The chunk encoder's column search has a build per instruction set (base/simd_build.hpp): every
// build this CPU has writes the scalar build's bytes, chunk for chunk, over columns of every kind the
// search tells apart (doubles, float32, grid multiples, constants, signed zeros, values whose
// predictions leave float32's range or overflow, faults), at lengths around the search's
// boundaries (the first 9 ticks, the 64-tick checks). The chunks also cover every decision
// (grid, float32, double, the unit norm of qw), so that no build is compared on one kind alone.
#include "replay_test_support.hpp"
#include "steadyhand/base/simd_build.hpp"
#include "support/simd_builds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

namespace sh {
namespace {

// What a column holds, tick by tick.
enum class Kind { Smooth, Float32, Grid10, Grid21, Grid40, Noise, Zero, NegativeZero, NearFloatMax, Huge, Steps };
constexpr int kKinds = 11;

double to_float32(double v) { return static_cast<double>(static_cast<float>(v)); }
double on_grid(double v, int e) { return std::ldexp(std::round(std::ldexp(v, e)), -e) + 0.0; }

// Column c's value at tick k (phase and scale from the scenario's generator).
double value(Kind kind, std::uint64_t k, double phase, double scale, Rng& noise) {
  const double t = static_cast<double>(k) * 0.001;
  const double smooth = scale * std::sin(phase + 3.0 * t) + 0.01 * noise.uniform(-1, 1) * scale * 1e-3;
  switch (kind) {
    case Kind::Smooth:
      return smooth;
    case Kind::Float32:
      return to_float32(smooth);
    case Kind::Grid10:
      return on_grid(smooth, 10);
    case Kind::Grid21:
      return on_grid(smooth, 21);
    case Kind::Grid40:
      return on_grid(smooth * 1e-3, 40);
    case Kind::Noise:
      return noise.uniform(-scale, scale);
    case Kind::Zero:
      return 0.0;
    case Kind::NegativeZero:
      return -0.0;
    case Kind::NearFloatMax:
      // Extrapolations of these leave float32's range.
      return static_cast<double>(std::numeric_limits<float>::max()) * (k % 2 == 0 ? 1.0 : -0.75);
    case Kind::Huge:
      // Extrapolations of these overflow to infinities.
      return std::numeric_limits<double>::max() * (k % 3 == 0 ? 1.0 : -1.0);
    case Kind::Steps:
      return static_cast<double>((k / 17) % 5) - 2.0;
  }
  return 0.0;
}

// The chunks' lengths, around the search's boundaries (the first 9 ticks, the 64-tick checks).
constexpr std::size_t kLengths[] = {1, 2, 8, 9, 10, 63, 64, 65, 128, 129, 1000, 4096};

// One scenario's chunk: every column a kind of its own (the quaternion now and then a real
// rotation's, which the unit norm predicts), and a fault now and then.
std::vector<TickRecord> scenario(std::uint64_t seed, std::size_t n) {
  Rng rng(Rng::derive(0xb0115ULL, seed));
  Kind kinds[7];
  double phase[7], scale[7];
  for (int c = 0; c < 7; ++c) {
    kinds[c] = static_cast<Kind>(rng.next_u64() % kKinds);
    phase[c] = rng.uniform(0, 6.28);
    scale[c] = std::ldexp(1.0, static_cast<int>(rng.next_u64() % 12) - 4);
  }
  const bool rotation = rng.next_u64() % 3 == 0;
  const bool faults = rng.next_u64() % 4 == 0;
  Rng noise(Rng::derive(0x4015eULL, seed));
  std::vector<TickRecord> recs;
  for (std::uint64_t k = 0; k < n; ++k) {
    TickRecord r = test::synthetic_record(k);
    double v[7];
    for (int c = 0; c < 7; ++c) v[c] = value(kinds[c], k, phase[c], scale[c], noise);
    r.input.pose.p = Vec3(v[0], v[1], v[2]);
    r.input.pose.q = Quat(v[3], v[4], v[5], v[6]);
    if (rotation) {
      const double t = static_cast<double>(k) * 0.001;
      Quat q(Eigen::AngleAxisd(0.3 * std::sin(phase[3] + t), Vec3(0.2, 0.5, 0.8).normalized()));
      if (kinds[3] == Kind::Float32)
        q = Quat(to_float32(q.w()), to_float32(q.x()), to_float32(q.y()), to_float32(q.z()));
      r.input.pose.q = q;
    }
    if (faults && k % 37 == 11) r.input.pose.p.y() = std::numeric_limits<double>::quiet_NaN();
    recs.push_back(r);
  }
  return recs;
}

// The code byte of every column of a chunk's raw payload, in payload order.
std::vector<unsigned> column_codes(const std::string& raw, std::size_t n) {
  std::vector<unsigned> codes;
  std::size_t at = 0;
  for (int c = 0; c < 7 && at < raw.size(); ++c) {
    const auto code = static_cast<unsigned char>(raw[at]);
    codes.push_back(code);
    at += (code & 0x20) != 0 ? 2 + 8 * n : 1 + ((code & 0x10) != 0 ? 4 : 8) * n;
  }
  return codes;
}

// The scenarios' chunks in the scalar build, the reference: they cover every decision.
TEST(ReplayBuilds, TheScenariosCoverEveryDecision) {
  std::set<std::string> decisions;
  for (std::uint64_t seed = 0; seed < 240; ++seed) {
    const std::size_t n = kLengths[seed % std::size(kLengths)];
    const std::vector<TickRecord> recs = scenario(seed, n);
    for (const std::uint16_t version : {std::uint16_t{3}, std::uint16_t{4}}) {
      const std::string scalar = encode_chunk(0, recs, 100, 1, version, SimdBuild::Scalar);
      const std::vector<unsigned> codes = column_codes(test::chunk_raw_payload(scalar), n);
      ASSERT_EQ(codes.size(), 7U);
      for (std::size_t i = 0; i < codes.size(); ++i) {
        const unsigned code = codes[i];
        decisions.insert((code & 0x20) != 0    ? "grid"
                         : (code & 0x0f) == 10 ? "unit norm"
                         : (code & 0x10) != 0  ? "float32"
                                               : "double");
      }
    }
  }
  EXPECT_EQ(decisions, (std::set<std::string>{"double", "float32", "grid", "unit norm"}));
}

// Each build beside Scalar (support/simd_builds.hpp), compared with it.
class ReplayBuild : public testing::TestWithParam<SimdBuild> {};

TEST_P(ReplayBuild, WritesTheScalarBuildsBytes) {
  const SimdBuild b = GetParam();
  SH_SKIP_UNLESS_CPU_HAS(b);
  for (std::uint64_t seed = 0; seed < 240; ++seed) {
    const std::size_t n = kLengths[seed % std::size(kLengths)];
    const std::vector<TickRecord> recs = scenario(seed, n);
    for (const std::uint16_t version : {std::uint16_t{3}, std::uint16_t{4}}) {
      const std::string scalar = encode_chunk(0, recs, 100, 1, version, SimdBuild::Scalar);
      ASSERT_EQ(encode_chunk(0, recs, 100, 1, version, b), scalar)
          << simd_build_name(b) << ", scenario " << seed << ", " << n << " ticks, version " << version;
      // The build chosen for every kernel, as a recording's writer calls it.
      const SimdBuildOverride chosen(b);
      ASSERT_EQ(encode_chunk(0, recs, 100, 1, version), scalar) << simd_build_name(b) << ", scenario " << seed;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SimdBuilds, ReplayBuild, test::kWiderSimdBuilds, test::SimdBuildParamName{});

}  // namespace
}  // namespace sh
