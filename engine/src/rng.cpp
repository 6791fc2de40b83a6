#include "steadyhand/engine/rng.hpp"

#include "sqrt_pair.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

// The walk's batches of normal finishes have an AVX2 build beside the baseline one on x86-64
// (GCC and Clang: the target attribute and __builtin_cpu_supports).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SH_HAVE_AVX2_BATCH 1
#else
#define SH_HAVE_AVX2_BATCH 0
#endif

namespace sh {

namespace {

std::uint64_t splitmix64(std::uint64_t& x) noexcept {
  x += 0x9E3779B97F4A7C15ull;
  std::uint64_t z = x;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

inline double log_of(double x) noexcept;

// log_of's series: the reciprocals 1/23, 1/21, …, 1/1, rounded as the division rounds them
// (correctly), once.
constexpr std::array<double, 12> kLogInverse = {1.0 / 23, 1.0 / 21, 1.0 / 19, 1.0 / 17, 1.0 / 15, 1.0 / 13,
                                                1.0 / 11, 1.0 / 9,  1.0 / 7,  1.0 / 5,  1.0 / 3,  1.0};
// ln 2 split into a part exact in a product with any int exponent and a small remainder.
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;

}  // namespace

Rng::Rng(std::uint64_t seed) noexcept {
  std::uint64_t x = seed;
  for (auto& w : s_) w = splitmix64(x);
}

double Rng::uniform(double a, double b) noexcept { return a + (b - a) * uniform(); }

double Rng::polar_normal(double u, double s) noexcept { return u * std::sqrt(-2.0 * log_of(s) / s); }

double Rng::normal() noexcept {
  double u = 0.0, s = 0.0;
  polar_draw(&u, &s);
  return polar_normal(u, s);
}

std::uint64_t Rng::derive(std::uint64_t seed, std::uint64_t stream) noexcept {
  // Two SplitMix64 rounds: one over the seed, one over that result mixed with the stream index,
  // so that neighbouring seeds and neighbouring streams give unrelated children.
  std::uint64_t x = seed;
  std::uint64_t y = splitmix64(x) ^ (stream * 0xD1B54A32D192ED03ull);
  return splitmix64(y);
}

double deterministic_log(double x) noexcept { return log_of(x); }

namespace {

inline double log_of(double x) noexcept {
  if (std::isnan(x) || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  // x = m·2^e with m in [1/√2, √2): frexp is exact. For a normal x it is read off the bits (the
  // same m and e, without the call).
  int e = 0;
  double m = 0.0;
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  const auto biased = static_cast<int>((bits >> 52) & 0x7FF);
  if (biased != 0) {
    e = biased - 1022;
    m = std::bit_cast<double>((bits & 0x800FFFFFFFFFFFFFull) | (std::uint64_t{1022} << 52));  // m in [0.5, 1)
  } else {
    m = std::frexp(x, &e);
  }
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    e -= 1;
  }
  // log m = 2·atanh(s) = 2(s + s³/3 + s⁵/5 + …) with |s| ≤ 0.1716: s² ≤ 0.0295, so 12 terms
  // bring the truncation error below 1e-19.
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double series = 0.0;
  for (const double inv : kLogInverse) series = series * s2 + inv;
  const double log_m = 2.0 * s * series;
  const double de = static_cast<double>(e);
  return de * kLn2Hi + (log_m + de * kLn2Lo);
}

// kLanes finishes in vector registers, each lane with the operations of polar_normal in its order
// (IEEE 754 arithmetic lane by lane, no contraction: the same bits). One finish is a chain of
// some 30 dependent operations, the logarithm's series most of them; side by side, the chains of
// a batch advance together. A batch with an s that is not a normal number in (0, 1) (a draw's s
// always is) takes the one-at-a-time path, which handles every value.
[[gnu::always_inline]] inline void finish_batch(const double* u, const double* s_in, double* out) noexcept {
  constexpr int kLanes = Rng::kLanes;
  using Lanes = double __attribute__((vector_size(kLanes * sizeof(double))));
  bool plain = true;
  for (int l = 0; l < kLanes; ++l) plain = plain && s_in[l] >= 0x1.0p-1022 && s_in[l] < 1.0;
  if (!plain) {
    for (int l = 0; l < kLanes; ++l) out[l] = Rng::polar_normal(u[l], s_in[l]);
    return;
  }
  // log_of's reduction, lane by lane: s = m·2^e with m in [1/√2, √2). Whether m is doubled is a
  // coin toss, so it is a product by 2 or by 1 (exact either way), not a branch to mispredict.
  Lanes m, de, x;
  for (int l = 0; l < kLanes; ++l) {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(s_in[l]);
    const double half_up = std::bit_cast<double>((bits & 0x800FFFFFFFFFFFFFull) | (std::uint64_t{1022} << 52));
    const bool low = half_up < 0.70710678118654752440;
    m[l] = half_up * (low ? 2.0 : 1.0);
    de[l] = static_cast<double>(static_cast<int>((bits >> 52) & 0x7FF) - 1022 - static_cast<int>(low));
    x[l] = s_in[l];
  }
  const Lanes s = (m - 1.0) / (m + 1.0);
  const Lanes s2 = s * s;
  Lanes series{};
  for (const double inv : kLogInverse) series = series * s2 + inv;
  const Lanes log_m = 2.0 * s * series;
  const Lanes log_x = de * kLn2Hi + (log_m + de * kLn2Lo);
  const Lanes ratio = -2.0 * log_x / x;
  Lanes root;
  static_assert(kLanes % 2 == 0);
  for (int l = 0; l < kLanes; l += 2) {
    const auto [r0, r1] = detail::sqrt_pair(ratio[l], ratio[l + 1]);
    root[l] = r0;
    root[l + 1] = r1;
  }
  for (int l = 0; l < kLanes; ++l) out[l] = u[l] * root[l];
}

// The batch built for the baseline x86-64 (SSE2) and, where there is one, for AVX2, whose 256-bit
// registers take a batch in half the instructions. Lane by lane the operations are the same and
// neither build contracts or fuses them (no FMA; -ffp-contract=off), so both give the same bits
// (tests/engine/test_rng.cpp compares them).
void finish_batch_baseline(const double* u, const double* s_in, double* out) noexcept { finish_batch(u, s_in, out); }
#if SH_HAVE_AVX2_BATCH
[[gnu::target("avx2")]] void finish_batch_avx2(const double* u, const double* s_in, double* out) noexcept {
  finish_batch(u, s_in, out);
}
#endif

using FinishBatch = void (*)(const double*, const double*, double*) noexcept;

FinishBatch pick_finish_batch() noexcept {
#if SH_HAVE_AVX2_BATCH
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) return &finish_batch_avx2;
#endif
  return &finish_batch_baseline;
}

// The build this CPU takes, chosen once when the program loads (as an ifunc would be), so that the
// walk's tick reads a constant instead of passing a function-local static's guard.
const FinishBatch kChosenFinishBatch = pick_finish_batch();

void polar_normals_with(FinishBatch finish, const double* u, const double* s, double* out, int n) noexcept {
  constexpr int kLanes = Rng::kLanes;
  int i = 0;
  for (; i + kLanes <= n; i += kLanes) finish(u + i, s + i, out + i);
  if (i == n) return;
  // The last few in a batch of their own, its other lanes filled with a value of the plain path:
  // a lone finish's chain would take as long as a whole batch.
  std::array<double, kLanes> tail_u{}, tail_s{}, tail_out{};
  tail_s.fill(0.5);
  std::copy(u + i, u + n, tail_u.begin());
  std::copy(s + i, s + n, tail_s.begin());
  finish(tail_u.data(), tail_s.data(), tail_out.data());
  std::copy(tail_out.begin(), tail_out.begin() + (n - i), out + i);
}

}  // namespace

void Rng::polar_normals(const double* u, const double* s, double* out, int n) noexcept {
  polar_normals_with(kChosenFinishBatch, u, s, out, n);
}

void Rng::polar_normals_baseline(const double* u, const double* s, double* out, int n) noexcept {
  polar_normals_with(&finish_batch_baseline, u, s, out, n);
}

bool Rng::polar_normals_use_avx2() noexcept { return kChosenFinishBatch != &finish_batch_baseline; }

}  // namespace sh
