#include "steadyhand/game/buzz_synth.hpp"
#include "steadyhand/base/errors.hpp"

#include "steadyhand/base/number_format.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace sh {

namespace {

// Mix of the two oscillators, and the intensity → loudness / cutoff mapping (see the header).
constexpr double kSquareShare = 0.6;
constexpr double kSawShare = 0.4;
constexpr double kQuietGain = 0.6;
constexpr double kIntensityGain = 0.4;
constexpr double kBaseCutoff_hz = 1200.0;
constexpr double kIntensityCutoff_hz = 4800.0;

// PolyBLEP residual: subtracting it from a naive step of height 2 at phase 0 rounds the
// discontinuity over one sample either side, which removes most of the aliasing.
double poly_blep(double t, double dt) noexcept {
  if (t < dt) {
    const double x = t / dt;
    return x + x - x * x - 1.0;
  }
  if (t > 1.0 - dt) {
    const double x = (t - 1.0) / dt;
    return x * x + x + x + 1.0;
  }
  return 0.0;
}

double clamp_intensity(double i) noexcept {
  if (!(i > 0.0)) return 0.0;  // also NaN
  return i < 1.0 ? i : 1.0;
}

// The program's: the rate and frequency are constants, the volume is checked where it is given
// (audio.volume).
[[noreturn]] void invalid(const char* field, double value, const std::string& problem) {
  throw ProgramError("BuzzSynth::BuzzSynth", std::string(field) + " " + format_double(value) + " " + problem);
}

}  // namespace

double buzz_intensity_from_penetration(double penetration_mm) noexcept {
  return clamp_intensity(penetration_mm / kBuzzFullIntensityPenetration_mm);
}

BuzzSynth::BuzzSynth(double sample_rate_hz, double frequency_hz, double volume)
    : rate_(sample_rate_hz), frequency_(frequency_hz), volume_(volume) {
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz)) {
    invalid("sample_rate_hz", sample_rate_hz, "is not a positive finite rate in Hz");
  }
  if (!(frequency_hz >= kBuzzMinFrequency_hz && frequency_hz <= kBuzzMaxFrequency_hz)) {
    invalid("frequency_hz", frequency_hz, "is outside [20, 2000] Hz");
  }
  if (!(frequency_hz < 0.5 * sample_rate_hz)) {
    invalid("frequency_hz", frequency_hz,
            "is not below the Nyquist frequency " + format_double(0.5 * sample_rate_hz) + " Hz");
  }
  if (!(volume >= 0.0 && volume <= 1.0)) invalid("volume", volume, "is outside [0, 1]");
  phase_step_ = frequency_hz / sample_rate_hz;
  attack_step_ = 1.0 / (kBuzzAttack_s * sample_rate_hz);
  release_step_ = 1.0 / (kBuzzRelease_s * sample_rate_hz);
  smooth_coeff_ = 1.0 - std::exp(-1.0 / (kBuzzIntensitySmoothing_s * sample_rate_hz));
}

void BuzzSynth::set_contact(bool contact, double intensity) noexcept {
  target_intensity_ = clamp_intensity(intensity);
  if (silent()) intensity_ = target_intensity_;  // a new buzz starts at its own intensity
  contact_ = contact;
}

void BuzzSynth::render(float* out, std::size_t frames) noexcept {
  if (silent()) {
    std::fill(out, out + frames, 0.0f);
    rest();
    return;
  }
  const double dt = phase_step_;
  const double two_pi_over_rate = 2.0 * std::numbers::pi / rate_;
  for (std::size_t n = 0; n < frames; ++n) {
    intensity_ += smooth_coeff_ * (target_intensity_ - intensity_);

    const double t = phase_;
    const double saw = 2.0 * t - 1.0 - poly_blep(t, dt);
    const double t_half = t < 0.5 ? t + 0.5 : t - 0.5;
    const double square = (t < 0.5 ? 1.0 : -1.0) + poly_blep(t, dt) - poly_blep(t_half, dt);
    // A falling saw on a square: both jump up at phase 0, so the blend spans the full ±1.
    const double raw = std::clamp(kSquareShare * square - kSawShare * saw, -1.0, 1.0);

    // One-pole low-pass: a convex blend of the input and its memory, so |lowpass_| ≤ 1 stays.
    const double cutoff_hz = kBaseCutoff_hz + kIntensityCutoff_hz * intensity_;
    const double a = 1.0 - std::exp(-two_pi_over_rate * cutoff_hz);
    lowpass_ = std::clamp(lowpass_ + a * (raw - lowpass_), -1.0, 1.0);

    const double gain = volume_ * (kQuietGain + kIntensityGain * intensity_);
    out[n] = static_cast<float>(gain * envelope_ * lowpass_);

    // Linear ramps, snapped to the ends within half a step (the rounding of the sum of
    // 1/N steps would otherwise miss 1 or 0 by an ulp and take one sample more).
    if (contact_) {
      envelope_ += attack_step_;
      if (envelope_ > 1.0 - 0.5 * attack_step_) envelope_ = 1.0;
    } else {
      envelope_ -= release_step_;
      if (envelope_ < 0.5 * release_step_) envelope_ = 0.0;
    }
    phase_ += dt;
    if (phase_ >= 1.0) phase_ -= 1.0;
    if (silent()) {
      // The release ended inside this buffer: rest at once, so the samples do not depend on
      // how the caller splits the stream into buffers.
      std::fill(out + n + 1, out + frames, 0.0f);
      rest();
      return;
    }
  }
}

void BuzzSynth::rest() noexcept {
  // Every buzz restarts from the same state: phase 0, empty filter, no intensity swell.
  phase_ = 0.0;
  lowpass_ = 0.0;
  intensity_ = target_intensity_;
}

}  // namespace sh
