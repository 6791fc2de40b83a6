// The buzz synthesis cost of one SDL audio buffer (512 frames at 48 kHz = 10.7 ms of sound):
// sounding (the per-sample oscillator, filter and envelope) and resting (a zero fill).
#include "steadyhand/game/buzz_synth.hpp"
#include "steadyhand/game/buzzer.hpp"

#include <benchmark/benchmark.h>

#include <vector>

namespace {

void BM_BuzzSynth_Buffer_Sounding(benchmark::State& state) {
  sh::BuzzSynth s(sh::kBuzzerSampleRate_hz, 110.0, 0.5);
  std::vector<float> buffer(sh::kBuzzerBufferFrames);
  double intensity = 0.0;
  for (auto _ : state) {
    // A changing intensity keeps the smoothing and the cutoff moving, as in the game.
    intensity = intensity >= 1.0 ? 0.0 : intensity + 0.01;
    s.set_contact(true, intensity);
    s.render(buffer.data(), buffer.size());
    benchmark::DoNotOptimize(buffer.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(buffer.size()));
}
BENCHMARK(BM_BuzzSynth_Buffer_Sounding);

void BM_BuzzSynth_Buffer_Silent(benchmark::State& state) {
  sh::BuzzSynth s(sh::kBuzzerSampleRate_hz, 110.0, 0.5);
  std::vector<float> buffer(sh::kBuzzerBufferFrames);
  for (auto _ : state) {
    s.render(buffer.data(), buffer.size());
    benchmark::DoNotOptimize(buffer.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(buffer.size()));
}
BENCHMARK(BM_BuzzSynth_Buffer_Silent);

}  // namespace

BENCHMARK_MAIN();
