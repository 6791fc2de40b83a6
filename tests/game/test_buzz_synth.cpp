// The synthesised buzz: silence out of contact, bounded amplitude, click-free envelope, the set
// fundamental, intensity → louder and brighter, determinism, no allocation while rendering.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/game/buzz_synth.hpp"

#include "support/alloc_counter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace sh {
namespace {

constexpr double kRate = 48000.0;
constexpr std::size_t kSecond = 48000;

std::vector<float> render(BuzzSynth& s, std::size_t frames) {
  std::vector<float> out(frames, 12345.0f);  // poison: every sample must be written
  s.render(out.data(), out.size());
  return out;
}

double peak(const std::vector<float>& v, std::size_t from = 0) {
  double p = 0.0;
  for (std::size_t i = from; i < v.size(); ++i) p = std::max(p, std::fabs(double(v[i])));
  return p;
}

double rms(const std::vector<float>& v) {
  double e = 0.0;
  for (float x : v) e += double(x) * double(x);
  return std::sqrt(e / double(v.size()));
}

double max_step(const std::vector<float>& v) {
  double m = 0.0;
  for (std::size_t i = 1; i < v.size(); ++i) m = std::max(m, std::fabs(double(v[i]) - v[i - 1]));
  return m;
}

// |DFT| of v at frequency f (Goertzel).
double magnitude_at(const std::vector<float>& v, double f) {
  const double w = 2.0 * std::numbers::pi * f / kRate;
  const double c = 2.0 * std::cos(w);
  double s1 = 0.0, s2 = 0.0;
  for (float x : v) {
    const double s0 = double(x) + c * s1 - s2;
    s2 = s1;
    s1 = s0;
  }
  return std::sqrt(s1 * s1 + s2 * s2 - c * s1 * s2);
}

// A synth already in steady contact (envelope 1, intensity settled).
BuzzSynth steady(double f, double volume, double intensity) {
  BuzzSynth s(kRate, f, volume);
  s.set_contact(true, intensity);
  render(s, kSecond / 10);
  return s;
}

TEST(BuzzSynth, SilentUntilContactAndExactlySilentAfterTheRelease) {
  BuzzSynth s(kRate, 110.0, 0.8);
  EXPECT_TRUE(s.silent());
  const auto before = render(s, 2000);
  EXPECT_EQ(peak(before), 0.0);

  s.set_contact(true, 0.5);
  EXPECT_FALSE(s.silent());
  const auto on = render(s, kSecond / 5);
  EXPECT_GT(peak(on), 0.3 * 0.8);

  s.set_contact(false, 0.5);
  const auto release_frames = static_cast<std::size_t>(std::ceil(kBuzzRelease_s * kRate));
  const auto off = render(s, release_frames + 2000);
  EXPECT_GT(peak(off), 0.0);                  // the release is a fade, not a cut
  EXPECT_EQ(peak(off, release_frames), 0.0);  // ... and it ends in true zeros
  EXPECT_TRUE(s.silent());
  EXPECT_EQ(peak(render(s, 5000)), 0.0);
}

TEST(BuzzSynth, AmplitudeNeverExceedsTheVolume) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double volume : {0.0, 0.25, 1.0}) {
    for (double f : {20.0, 110.0, 2000.0}) {
      for (double intensity : {0.0, 0.5, 1.0, 7.0, -3.0, nan}) {
        BuzzSynth s(kRate, f, volume);
        s.set_contact(true, intensity);
        const auto v = render(s, kSecond / 4);
        EXPECT_LE(peak(v), static_cast<float>(volume))
            << "volume " << volume << " f " << f << " intensity " << intensity;
        if (volume > 0.0 && f < 1000.0) {
          EXPECT_GT(peak(v), 0.4 * volume);
        }
      }
    }
  }
}

TEST(BuzzSynth, AttackRampsUpWithoutAClick) {
  const double volume = 1.0;
  BuzzSynth s(kRate, 110.0, volume);
  s.set_contact(true, 1.0);
  const double attack_step = 1.0 / (kBuzzAttack_s * kRate);
  const auto attack_frames = static_cast<std::size_t>(std::ceil(kBuzzAttack_s * kRate));
  double envelope = s.envelope();
  EXPECT_EQ(envelope, 0.0);
  for (std::size_t n = 0; n < attack_frames; ++n) {
    float x = 0.0f;
    s.render(&x, 1);
    // The output is bounded by the ramp: no sample jumps ahead of the envelope.
    EXPECT_LE(std::fabs(x), volume * attack_step * double(n) + 1e-6) << "sample " << n;
    EXPECT_LE(s.envelope() - envelope, attack_step * (1.0 + 1e-9));
    EXPECT_GE(s.envelope(), envelope);
    envelope = s.envelope();
  }
  EXPECT_DOUBLE_EQ(s.envelope(), 1.0);
}

TEST(BuzzSynth, ReleaseFadesOutWithoutAClick) {
  // Intensity 0 (the darkest tone): the waveform itself moves slowly, so a hard cut would show
  // as a step far larger than any step of the sustained buzz.
  const double volume = 1.0;
  BuzzSynth held = steady(110.0, volume, 0.0);
  const double sustained_step = max_step(render(held, kSecond / 2));

  BuzzSynth s = steady(110.0, volume, 0.0);
  // Stop at every phase of a period: the worst case is stopping at the peak.
  for (int k = 0; k < 40; ++k) {
    const float last_held = render(s, 11).back();
    BuzzSynth t = s;
    t.set_contact(false, 0.0);
    auto tail = render(t, 2000);
    tail.insert(tail.begin(), last_held);  // the step into the first released sample counts too
    EXPECT_LE(max_step(tail), 1.05 * sustained_step + volume / (kBuzzRelease_s * kRate));
    // The last non-zero sample is within one envelope step of zero.
    const auto last = std::find_if(tail.rbegin(), tail.rend(), [](float x) { return x != 0.0f; });
    ASSERT_NE(last, tail.rend());
    EXPECT_LE(std::fabs(*last), volume / (kBuzzRelease_s * kRate) + 1e-6);
  }
  // The sustained step is well below the sustained peak: the bound above has teeth.
  EXPECT_LT(sustained_step, 0.5 * peak(render(held, kSecond / 10)));
}

TEST(BuzzSynth, FundamentalIsTheSetFrequency) {
  for (double f : {50.0, 110.0, 120.0, 333.0}) {
    for (double intensity : {0.0, 1.0}) {
      BuzzSynth s = steady(f, 0.5, intensity);
      const auto v = render(s, kSecond);  // 1 s: 1 Hz bins
      // The DFT peaks at f: not at a neighbouring bin, a sub-harmonic or a harmonic.
      std::vector<double> others;
      for (int d = -10; d <= 10; ++d) {
        if (d != 0) others.push_back(f + d);
      }
      for (double r : {1.0 / 4, 1.0 / 3, 1.0 / 2, 2.0 / 3, 3.0 / 2, 2.0, 3.0, 4.0}) {
        others.push_back(std::round(f * r));
      }
      const double at_f = magnitude_at(v, f);
      for (double g : others) EXPECT_GT(at_f, magnitude_at(v, g)) << "f " << f << " vs " << g;
      // One upward zero crossing per period.
      int up = 0;
      for (std::size_t i = 1; i < v.size(); ++i) up += (v[i - 1] < 0.0f && v[i] >= 0.0f);
      EXPECT_NEAR(up, f, 1.0) << "intensity " << intensity;
    }
  }
}

TEST(BuzzSynth, DeeperContactIsLouderAndBrighter) {
  BuzzSynth light = steady(110.0, 0.5, 0.0);
  BuzzSynth deep = steady(110.0, 0.5, 1.0);
  const auto a = render(light, kSecond / 2);
  const auto b = render(deep, kSecond / 2);
  EXPECT_GT(rms(b), 1.5 * rms(a));
  // Brightness: the share of high-frequency energy (the 10th–30th harmonics vs the fundamental).
  auto brightness = [](const std::vector<float>& v) {
    double hi = 0.0;
    for (int k = 10; k <= 30; ++k) hi += magnitude_at(v, 110.0 * k);
    return hi / magnitude_at(v, 110.0);
  };
  EXPECT_GT(brightness(b), 1.5 * brightness(a));
}

TEST(BuzzSynth, IntensityFollowsPenetrationUpToTwoMillimetres) {
  EXPECT_EQ(buzz_intensity_from_penetration(0.0), 0.0);
  EXPECT_DOUBLE_EQ(buzz_intensity_from_penetration(1.0), 0.5);
  EXPECT_EQ(buzz_intensity_from_penetration(kBuzzFullIntensityPenetration_mm), 1.0);
  EXPECT_EQ(buzz_intensity_from_penetration(5.0), 1.0);
  EXPECT_EQ(buzz_intensity_from_penetration(-1.0), 0.0);
  EXPECT_EQ(buzz_intensity_from_penetration(std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_EQ(buzz_intensity_from_penetration(std::numeric_limits<double>::infinity()), 1.0);
}

// A contact schedule: on at 0.5 intensity, deeper, off, on again before the release ends, off.
std::vector<float> play_schedule(std::size_t block) {
  struct Event {
    std::size_t at;
    bool contact;
    double intensity;
  };
  const Event events[] = {{1000, true, 0.5},   {6000, true, 1.0},  {12000, false, 1.0}, {12300, true, 0.2},
                          {20000, false, 0.2}, {30000, true, 0.7}, {40000, false, 0.0}};
  BuzzSynth s(kRate, 117.0, 0.7);
  std::vector<float> out(kSecond);
  std::size_t n = 0, e = 0;
  while (n < out.size()) {
    while (e < std::size(events) && events[e].at <= n) {
      s.set_contact(events[e].contact, events[e].intensity);
      ++e;
    }
    std::size_t len = std::min(block, out.size() - n);
    if (e < std::size(events)) len = std::min(len, events[e].at - n);
    s.render(out.data() + n, len);
    n += len;
  }
  return out;
}

TEST(BuzzSynth, SameCallsGiveBitIdenticalSamplesWhateverTheBufferSize) {
  const auto reference = play_schedule(512);
  EXPECT_GT(peak(reference), 0.0);
  EXPECT_EQ(play_schedule(512), reference);
  EXPECT_EQ(play_schedule(1), reference);
  EXPECT_EQ(play_schedule(97), reference);
  EXPECT_EQ(play_schedule(kSecond), reference);
}

TEST(BuzzSynth, RenderDoesNotAllocate) {
  BuzzSynth s(kRate, 110.0, 0.5);
  std::vector<float> buffer(512);
  test::start_counting_allocations();
  for (int i = 0; i < 200; ++i) {
    s.set_contact(i % 50 < 30, 0.01 * i);
    s.render(buffer.data(), buffer.size());
  }
  const auto count = test::stop_counting_allocations();
  EXPECT_EQ(count.operator_new, 0);
}

TEST(BuzzSynth, RejectsOutOfRangeSettingsNamingTheFieldAndValue) {
  auto message = [](double rate, double f, double volume) {
    try {
      BuzzSynth s(rate, f, volume);
    } catch (const ProgramError& e) {
      return std::string(e.what());
    }
    return std::string("(no exception)");
  };
  EXPECT_EQ(message(kRate, 110.0, 1.5), "BuzzSynth::BuzzSynth: volume 1.5 is outside [0, 1]");
  EXPECT_EQ(message(kRate, 110.0, -0.1), "BuzzSynth::BuzzSynth: volume -0.1 is outside [0, 1]");
  EXPECT_EQ(message(kRate, 5.0, 0.5), "BuzzSynth::BuzzSynth: frequency_hz 5 is outside [20, 2000] Hz");
  EXPECT_NE(message(kRate, std::nan(""), 0.5).find("frequency_hz nan"), std::string::npos);
  EXPECT_NE(message(0.0, 110.0, 0.5).find("sample_rate_hz 0"), std::string::npos);
  EXPECT_EQ(message(3000.0, 1600.0, 0.5),
            "BuzzSynth::BuzzSynth: frequency_hz 1600 is not below the Nyquist frequency 1500 Hz");
}

}  // namespace
}  // namespace sh
