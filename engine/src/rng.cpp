#include "steadyhand/engine/rng.hpp"

#include "sqrt_pair.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

// The batched draws and finishes have AVX2 and AVX-512 builds beside the scalar and baseline ones
// on x86-64 (base/simd_build.hpp).
#include "steadyhand/base/simd_intrinsics.hpp"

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

// The lanes of a batch of finishes, in vector registers (GCC and Clang vector extensions).
using Lanes = double __attribute__((vector_size(Rng::kLanes * sizeof(double))));

// The square roots of a batch, two to an SSE2 instruction (each correctly rounded).
[[gnu::always_inline]] inline void roots_in_pairs(const Lanes& ratio, Lanes& root) noexcept {
  static_assert(Rng::kLanes % 2 == 0);
  for (int l = 0; l < Rng::kLanes; l += 2) {
    const auto [r0, r1] = detail::sqrt_pair(ratio[l], ratio[l + 1]);
    root[l] = r0;
    root[l + 1] = r1;
  }
}

// kLanes finishes in vector registers, each lane with the operations of polar_normal in its order
// (IEEE 754 arithmetic lane by lane, no contraction: the same bits). One finish is a chain of
// some 30 dependent operations, the logarithm's series most of them; side by side, the chains of
// a batch advance together. This part computes −2 ln s / s, whose square roots each build takes
// in its own instructions. A batch with an s that is not a normal number in (0, 1) (a draw's s
// always is) takes the one-at-a-time path, which handles every value: then out is written and
// false returned.
[[gnu::always_inline]] inline bool batch_ratio(const double* u, const double* s_in, double* out,
                                               Lanes& ratio) noexcept {
  constexpr int kLanes = Rng::kLanes;
  bool plain = true;
  for (int l = 0; l < kLanes; ++l) plain = plain && s_in[l] >= 0x1.0p-1022 && s_in[l] < 1.0;
  if (!plain) {
    for (int l = 0; l < kLanes; ++l) out[l] = Rng::polar_normal(u[l], s_in[l]);
    return false;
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
  ratio = -2.0 * log_x / x;
  return true;
}

// The finish's last product, u·√ratio, lane by lane.
[[gnu::always_inline]] inline void batch_products(const double* u, const Lanes& root, double* out) noexcept {
  for (int l = 0; l < Rng::kLanes; ++l) out[l] = u[l] * root[l];
}

// Each generator's `per` polar draws, one generator after another, as polar_draw makes them.
void draws_one_by_one(Rng* gens, int n, int per, double* u, double* s) noexcept {
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < per; ++c) gens[i].polar_draw(&u[c * n + i], &s[c * n + i]);
}

// The scalar build, each lane polar_normal itself: the reference every other build's bits are
// compared with (tests/engine/test_rng.cpp).
void finish_batch_scalar(const double* u, const double* s_in, double* out) noexcept {
  for (int l = 0; l < Rng::kLanes; ++l) out[l] = Rng::polar_normal(u[l], s_in[l]);
}

// The batch built for the baseline x86-64 (SSE2) and, where there is one, for AVX2 and AVX-512,
// whose 256- and 512-bit registers take a batch in a half and a quarter of the instructions. Lane
// by lane the operations are the same and no build contracts or fuses them (no FMA;
// -ffp-contract=off), so all give the same bits.
[[gnu::always_inline]] inline void finish_batch_in_pairs(const double* u, const double* s_in, double* out) noexcept {
  Lanes ratio, root;
  if (!batch_ratio(u, s_in, out, ratio)) return;
  roots_in_pairs(ratio, root);
  batch_products(u, root, out);
}

void finish_batch_baseline(const double* u, const double* s_in, double* out) noexcept {
  finish_batch_in_pairs(u, s_in, out);
}

#if SH_HAVE_SIMD_BUILDS
SH_AVX512_BEGIN

[[gnu::target("avx2")]] void finish_batch_avx2(const double* u, const double* s_in, double* out) noexcept {
  finish_batch_in_pairs(u, s_in, out);
}

// Its square roots eight to an instruction.
[[gnu::target("avx512f,avx512dq")]] void finish_batch_avx512(const double* u, const double* s_in,
                                                             double* out) noexcept {
  Lanes ratio, root;
  if (!batch_ratio(u, s_in, out, ratio)) return;
  static_assert(Rng::kLanes % 8 == 0);
  alignas(64) double r[Rng::kLanes];
  std::memcpy(r, &ratio, sizeof r);
  for (int l = 0; l < Rng::kLanes; l += 8) _mm512_store_pd(r + l, _mm512_sqrt_pd(_mm512_load_pd(r + l)));
  std::memcpy(&root, r, sizeof r);
  batch_products(u, root, out);
}

// xoshiro256**'s step (Rng::next_u64) in eight lanes: its output, and the state words advanced.
[[gnu::always_inline, gnu::target("avx512f,avx512dq")]] inline __m512i next_u64_lanes(__m512i* w) noexcept {
  const __m512i s1_5 = _mm512_add_epi64(w[1], _mm512_slli_epi64(w[1], 2));
  const __m512i rot = _mm512_rol_epi64(s1_5, 7);
  const __m512i result = _mm512_add_epi64(rot, _mm512_slli_epi64(rot, 3));
  const __m512i t = _mm512_slli_epi64(w[1], 17);
  const __m512i s2 = _mm512_xor_si512(w[2], w[0]);
  const __m512i s3 = _mm512_xor_si512(w[3], w[1]);
  w[1] = _mm512_xor_si512(w[1], s2);
  w[0] = _mm512_xor_si512(w[0], s3);
  w[2] = _mm512_xor_si512(s2, t);
  w[3] = _mm512_rol_epi64(s3, 45);
  return result;
}

// Rng::uniform's 2u − 1 in eight lanes: the top 53 bits to a double (exact), times 2⁻⁵³ (exact),
// then the product by 2 and the difference, rounded as the scalar code rounds them.
[[gnu::always_inline, gnu::target("avx512f,avx512dq")]] inline __m512d centred_uniform_lanes(__m512i bits) noexcept {
  const __m512d unit = _mm512_mul_pd(_mm512_cvtepu64_pd(_mm512_srli_epi64(bits, 11)), _mm512_set1_pd(0x1.0p-53));
  return _mm512_sub_pd(_mm512_mul_pd(_mm512_set1_pd(2.0), unit), _mm512_set1_pd(1.0));
}

// The index of word k of lane l's generator, 4l + k, in words from the block's first generator.
[[gnu::always_inline, gnu::target("avx512f,avx512dq")]] inline __m512i word_index(int k) noexcept {
  return _mm512_add_epi64(_mm512_setr_epi64(0, 4, 8, 12, 16, 20, 24, 28), _mm512_set1_epi64(k));
}

// Up to sixteen generators' draws side by side, one lane each, in two blocks of eight (two sets of
// registers, so that their rounds overlap). Every round, every lane takes two outputs (u, v) as
// polar_draw does, and a lane that still needs draws keeps the pair as its next one when s falls
// in (0, 1). A lane's outputs are exactly its generator's own sequence (the lanes never mix), and
// its state is taken as it was after the round that gave its last draw: the rounds it ran beyond
// are thrown away. So the rounds advance every lane alike, their state words a chain of a few
// instructions that does not wait on the rejections, which become masks instead of unpredictable
// branches. The draws gather in registers, kPer rows of each block, stored once at the end.
template <int kPer>
[[gnu::always_inline, gnu::target("avx512f,avx512dq")]] inline void draws_avx512_pass(Rng* gens, int n, int p0,
                                                                                      double* u, double* s) noexcept {
  constexpr int kBlocks = 2;
  __m512i w[kBlocks][4], done[kBlocks][4], kept[kBlocks];
  __m512d row_u[kBlocks][kPer], row_s[kBlocks][kPer];
  __mmask8 live[kBlocks], pending[kBlocks];
  for (int blk = 0; blk < kBlocks; ++blk) {
    const int b0 = p0 + 8 * blk;
    const int lanes = std::clamp(n - b0, 0, 8);
    live[blk] = pending[blk] = static_cast<__mmask8>((1u << lanes) - 1u);
    // Lane l's words k are the generator's s_[k] (an Rng is its four words, see draws_avx512).
    const std::uint64_t* words = lanes > 0 ? reinterpret_cast<const std::uint64_t*>(gens + b0) : nullptr;
    for (int k = 0; k < 4; ++k)
      done[blk][k] = w[blk][k] =
          _mm512_mask_i64gather_epi64(_mm512_setzero_si512(), live[blk], word_index(k), words, 8);
    kept[blk] = _mm512_setzero_si512();
    for (int c = 0; c < kPer; ++c) row_u[blk][c] = row_s[blk][c] = _mm512_setzero_pd();
  }
  while ((pending[0] | pending[1]) != 0) {
    for (int blk = 0; blk < kBlocks; ++blk) {
      const __m512d uu = centred_uniform_lanes(next_u64_lanes(w[blk]));
      const __m512d vv = centred_uniform_lanes(next_u64_lanes(w[blk]));
      const __m512d ss = _mm512_add_pd(_mm512_mul_pd(uu, uu), _mm512_mul_pd(vv, vv));
      const auto accept = static_cast<__mmask8>(pending[blk] & _mm512_cmp_pd_mask(ss, _mm512_setzero_pd(), _CMP_GT_OQ) &
                                                _mm512_cmp_pd_mask(ss, _mm512_set1_pd(1.0), _CMP_LT_OQ));
      for (int c = 0; c < kPer; ++c) {
        const auto slot = static_cast<__mmask8>(accept & _mm512_cmpeq_epi64_mask(kept[blk], _mm512_set1_epi64(c)));
        row_u[blk][c] = _mm512_mask_mov_pd(row_u[blk][c], slot, uu);
        row_s[blk][c] = _mm512_mask_mov_pd(row_s[blk][c], slot, ss);
      }
      // A lane still drawing takes this round's state.
      for (int k = 0; k < 4; ++k) done[blk][k] = _mm512_mask_mov_epi64(done[blk][k], pending[blk], w[blk][k]);
      kept[blk] = _mm512_mask_add_epi64(kept[blk], accept, kept[blk], _mm512_set1_epi64(1));
      pending[blk] = static_cast<__mmask8>(live[blk] & _mm512_cmplt_epi64_mask(kept[blk], _mm512_set1_epi64(kPer)));
    }
  }
  for (int blk = 0; blk < kBlocks; ++blk) {
    const int b0 = p0 + 8 * blk;
    if (live[blk] == 0) continue;
    for (int c = 0; c < kPer; ++c) {
      _mm512_mask_storeu_pd(u + c * n + b0, live[blk], row_u[blk][c]);
      _mm512_mask_storeu_pd(s + c * n + b0, live[blk], row_s[blk][c]);
    }
    auto* words = reinterpret_cast<std::uint64_t*>(gens + b0);
    for (int k = 0; k < 4; ++k) _mm512_mask_i64scatter_epi64(words, live[blk], word_index(k), done[blk][k], 8);
  }
}

template <int kPer>
[[gnu::target("avx512f,avx512dq")]] void draws_avx512_of(Rng* gens, int n, double* u, double* s) noexcept {
  for (int p0 = 0; p0 < n; p0 += 16) draws_avx512_pass<kPer>(gens, n, p0, u, s);
}

// The walk takes three draws a generator; up to four gather in registers, more one by one. The
// generators' words are read and written in place, eight lanes at once: an Rng is its four state
// words and nothing else (a standard-layout class whose only member they are, so a pointer to it
// is one to its first word).
static_assert(sizeof(Rng) == 4 * sizeof(std::uint64_t) && std::is_standard_layout_v<Rng>);
[[gnu::target("avx512f,avx512dq")]] void draws_avx512(Rng* gens, int n, int per, double* u, double* s) noexcept {
  switch (per) {
    case 1:
      return draws_avx512_of<1>(gens, n, u, s);
    case 2:
      return draws_avx512_of<2>(gens, n, u, s);
    case 3:
      return draws_avx512_of<3>(gens, n, u, s);
    case 4:
      return draws_avx512_of<4>(gens, n, u, s);
    default:
      return draws_one_by_one(gens, n, per, u, s);
  }
}
SH_AVX512_END
#endif

using FinishBatch = void (*)(const double*, const double*, double*) noexcept;
using Draws = void (*)(Rng*, int, int, double*, double*) noexcept;

// The finishes of build b, one this CPU has (chosen_simd_build's, or checked by the caller).
FinishBatch finish_of(SimdBuild b) noexcept {
  switch (b) {
    case SimdBuild::Scalar:
      return &finish_batch_scalar;
#if SH_HAVE_SIMD_BUILDS
    case SimdBuild::Avx2:
      return &finish_batch_avx2;
    case SimdBuild::Avx512:
      return &finish_batch_avx512;
#endif
    default:
      return &finish_batch_baseline;
  }
}

// The draws of build b, one this CPU has: AVX-512's side by side, every other build's one by one.
Draws draws_of(SimdBuild b) noexcept {
#if SH_HAVE_SIMD_BUILDS
  if (b == SimdBuild::Avx512) return &draws_avx512;
#endif
  static_cast<void>(b);
  return &draws_one_by_one;
}

// A build the caller names but this CPU lacks runs as Scalar.
SimdBuild runnable(SimdBuild b) noexcept { return has_simd_build(b) ? b : SimdBuild::Scalar; }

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

Rng::Build Rng::chosen_build() noexcept { return chosen_simd_build(); }

bool Rng::has_build(Build b) noexcept { return has_simd_build(b); }

const char* Rng::build_name(Build b) noexcept { return simd_build_name(b); }

void Rng::polar_normals(const double* u, const double* s, double* out, int n) noexcept {
  polar_normals_with(finish_of(chosen_simd_build()), u, s, out, n);
}

void Rng::polar_normals(Build b, const double* u, const double* s, double* out, int n) noexcept {
  polar_normals_with(finish_of(runnable(b)), u, s, out, n);
}

void Rng::polar_draws(Rng* gens, int n, int per, double* u, double* s) noexcept {
  draws_of(chosen_simd_build())(gens, n, per, u, s);
}

void Rng::polar_draws(Build b, Rng* gens, int n, int per, double* u, double* s) noexcept {
  draws_of(runnable(b))(gens, n, per, u, s);
}

}  // namespace sh
