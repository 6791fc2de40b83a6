#pragma once
/// The buzz of a buzz-wire game, synthesised: pure, deterministic, no SDL, no allocation while
/// rendering. The SDL device that plays it is buzzer.hpp.
#include <cstddef>

namespace sh {

/// Attack and release of the contact envelope, s: short enough to feel instant, long enough that
/// starting or stopping the buzz never clicks (a linear ramp over ≥ 240 samples at 48 kHz).
inline constexpr double kBuzzAttack_s = 0.005;
inline constexpr double kBuzzRelease_s = 0.020;
/// Time constant of the intensity smoothing, s (changes of loudness/brightness do not zipper).
inline constexpr double kBuzzIntensitySmoothing_s = 0.010;
/// Valid fundamental frequencies, Hz (mains hum is 100/120 Hz).
inline constexpr double kBuzzMinFrequency_hz = 20.0;
inline constexpr double kBuzzMaxFrequency_hz = 2000.0;
/// Penetration (mm) of the ring into the wire at which the buzz reaches full intensity.
inline constexpr double kBuzzFullIntensityPenetration_mm = 2.0;

/// Intensity 0..1 for a ring-wire overlap depth (mm): linear up to
/// kBuzzFullIntensityPenetration_mm, then 1. Not finite or ≤ 0 ⇒ 0.
double buzz_intensity_from_penetration(double penetration_mm) noexcept;

/// A harsh electric buzz: 0.6 square + 0.4 falling sawtooth at the fundamental (both
/// band-limited with PolyBLEP, so no aliasing whine), through a one-pole low-pass so the upper
/// harmonics are tamed.
///
/// Intensity i ∈ [0, 1] (clamped; NaN ⇒ 0) maps to
///   loudness   = volume · (0.6 + 0.4 i)             (i = 0 is still clearly audible)
///   brightness = low-pass cutoff 1200 Hz + 4800 Hz · i  (deeper contact sounds harsher)
/// and is smoothed with kBuzzIntensitySmoothing_s. The output is multiplied by a linear envelope
/// that rises to 1 over kBuzzAttack_s while in contact and falls to 0 over kBuzzRelease_s after;
/// once it is 0 the output is exactly 0.0f. |sample| ≤ volume always.
///
/// State: oscillator phase, filter memory, envelope, smoothed intensity. Same construction and
/// same calls ⇒ bit-identical samples.
class BuzzSynth {
 public:
  /// sample_rate_hz > 0; frequency_hz in [kBuzzMinFrequency_hz, kBuzzMaxFrequency_hz] and below
  /// the Nyquist frequency; volume in [0, 1]. Otherwise ProgramError naming the value (the
  /// volume is checked where it is given, audio.volume).
  BuzzSynth(double sample_rate_hz, double frequency_hz, double volume);

  /// Contact on/off and its intensity 0..1; takes effect from the next rendered sample.
  void set_contact(bool contact, double intensity) noexcept;

  /// Writes `frames` mono samples in [-volume, volume] to out. noexcept, allocation-free.
  void render(float* out, std::size_t frames) noexcept;

  /// True when not in contact and the release has finished: render() writes zeros.
  bool silent() const noexcept { return !contact_ && envelope_ <= 0.0; }
  /// The envelope gain 0..1 that the next sample will carry.
  double envelope() const noexcept { return envelope_; }
  double sample_rate_hz() const noexcept { return rate_; }
  double frequency_hz() const noexcept { return frequency_; }
  double volume() const noexcept { return volume_; }

 private:
  void rest() noexcept;

  double rate_;
  double frequency_;
  double volume_;
  double phase_step_;    // cycles per sample
  double attack_step_;   // envelope rise per sample
  double release_step_;  // envelope fall per sample
  double smooth_coeff_;  // one-pole coefficient of the intensity smoothing

  bool contact_ = false;
  double target_intensity_ = 0.0;
  double intensity_ = 0.0;  // smoothed
  double phase_ = 0.0;      // [0, 1)
  double lowpass_ = 0.0;    // filter memory
  double envelope_ = 0.0;
};

}  // namespace sh
