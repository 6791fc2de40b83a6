#pragma once
/// The engine's only source of randomness: xoshiro256** seeded through SplitMix64, with our own
/// uniform and normal transforms, so that a seed gives the same numbers on every machine and
/// compiler (no std::*_distribution, no libm transcendental functions).
#include <array>
#include <cstdint>

#include "steadyhand/base/simd_build.hpp"

namespace sh {

/// Deterministic pseudo-random generator (xoshiro256**, Blackman & Vigna 2018).
/// Every member is noexcept and allocation-free, so it may be used inside per-tick functions.
class Rng {
 public:
  /// The four state words are the first four outputs of SplitMix64 started at `seed`.
  explicit Rng(std::uint64_t seed = 0) noexcept;

  /// The next raw 64-bit output.
  std::uint64_t next_u64() noexcept;

  /// Uniform in [0, 1): the top 53 bits of next_u64() times 2⁻⁵³ (exact, every value a
  /// multiple of 2⁻⁵³).
  double uniform() noexcept;

  /// Uniform in [a, b): a + (b − a)·uniform().
  double uniform(double a, double b) noexcept;

  /// Standard normal (mean 0, variance 1) by Marsaglia's polar method. Only the first of the two
  /// values the method yields is returned, so the generator's whole state stays in state().
  /// Uses sqrt (exact in IEEE 754) and our own deterministic logarithm, never std::log.
  double normal() noexcept;

  /// The polar method's draw for one normal, without its finishing arithmetic: the accepted u in
  /// (−1, 1) and s = u² + v² in (0, 1). normal() is polar_normal(u, s) of this draw, so a batch of
  /// draws finished together (polar_normals) gives the same numbers and the same state.
  void polar_draw(double* u, double* s) noexcept;

  /// The polar method's finish: u·√(−2 ln s / s), with deterministic_log.
  static double polar_normal(double u, double s) noexcept;

  /// The instruction sets the batched functions below are built for (simd_build.hpp): every build
  /// gives the same bits, which tests compare with the Scalar build's (polar_normal, polar_draw).
  using Build = SimdBuild;
  /// The build the batched functions take: chosen_simd_build() (the widest this CPU has).
  static Build chosen_build() noexcept;
  /// Whether this CPU can run build `b`.
  static bool has_build(Build b) noexcept;
  /// "baseline", "avx2" or "avx512".
  static const char* build_name(Build b) noexcept;

  /// polar_normal over a batch, out[i] from u[i] and s[i] (independent, so they overlap in time).
  static void polar_normals(const double* u, const double* s, double* out, int n) noexcept;
  /// polar_normals in build `b`; a build this CPU lacks (has_build) computes as Scalar does.
  static void polar_normals(Build b, const double* u, const double* s, double* out, int n) noexcept;
  /// How many finishes polar_normals computes side by side (in vector registers).
  static constexpr int kLanes = 16;

  /// `per` polar draws from each of the n generators gens[0..n), each in its own stream's order:
  /// the c-th draw of generator i into u[c·n + i] and s[c·n + i], and every generator left as
  /// `per` calls of polar_draw would leave it. The generators are independent, so their draws
  /// (and their rejections, a coin toss each) can advance side by side in vector lanes.
  static void polar_draws(Rng* gens, int n, int per, double* u, double* s) noexcept;
  /// polar_draws in build `b` (only Avx512 has draws of its own: the others draw one by one, as
  /// Scalar does); a build this CPU lacks draws as Scalar does.
  static void polar_draws(Build b, Rng* gens, int n, int per, double* u, double* s) noexcept;

  /// The four state words, e.g. for hashing a simulation state.
  const std::array<std::uint64_t, 4>& state() const noexcept { return s_; }

  /// A seed for an independent child stream `stream` of `seed` (SplitMix64 finaliser over both),
  /// e.g. one generator per control point: Rng(Rng::derive(seed, i)).
  static std::uint64_t derive(std::uint64_t seed, std::uint64_t stream) noexcept;

 private:
  std::array<std::uint64_t, 4> s_{};
};

// The generator's steps are defined here, inline: a caller drawing many numbers (the walk, 27
// normals a tick) then keeps the four state words in registers instead of a call and a round trip
// through memory for every word it draws. The operations, and so the numbers, are the same.
inline std::uint64_t Rng::next_u64() noexcept {
  const auto rotl = [](std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); };
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

inline double Rng::uniform() noexcept { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

inline void Rng::polar_draw(double* u_out, double* s_out) noexcept {
  for (;;) {
    const double u = 2.0 * uniform() - 1.0;
    const double v = 2.0 * uniform() - 1.0;
    const double s = u * u + v * v;
    if (s > 0.0 && s < 1.0) {
      *u_out = u;
      *s_out = s;
      return;
    }
  }
}

/// Natural logarithm of a positive finite double from + − × ÷ only (range reduction by the
/// exponent, then the atanh series), so its result is identical on every IEEE 754 machine.
/// Absolute error below 1e-15 for x in [2⁻⁵³, 1]. Returns −inf for 0, NaN for x < 0 or NaN.
double deterministic_log(double x) noexcept;

}  // namespace sh
