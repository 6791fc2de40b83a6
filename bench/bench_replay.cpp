// Headless replay speed: a 60 s follower session (recorded in memory, 1000-tick chunks) decoded
// and re-simulated with every hash checked. Reports ticks per second and the multiple of real
// time (1 kHz); the target is >= 100x. Also the encoded size of 10 minutes at 1 kHz.
// Run: build/release/bin/bench_replay --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "steadyhand/engine/assets.hpp"
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/rng.hpp"
#include "steadyhand/replays/crc32c.hpp"
#include "steadyhand/replays/driver.hpp"
#include "steadyhand/replays/format.hpp"
#include "steadyhand/replays/header.hpp"

#include <benchmark/benchmark.h>

#include <vector>

namespace {

using namespace sh;

// A replay file of `seconds` of the follower on `pathway`, built in memory with the writer's encoding.
std::string recording(int pathway, Method m, InputKind kind, double seconds) {
  ReplayHeader h;
  h.config.pathway = load_pathway_spec(builtin_pathway_path(pathway, sh::assets_dir()));
  h.config.method = m;
  h.config.input = kind;
  h.config.rules.timeout_s = 1e9;
  h.device = "follower";
  h.program_version = "bench";
  const std::string json = replay_header_json(h);
  std::string file = encode_file_header("bench", static_cast<std::uint32_t>(json.size()), crc32c(json)) + json;
  Session s(h.config);
  PathFollower f(FollowerSettings{}, Rng::derive(1, 0xf0110e5ULL));
  std::vector<TickRecord> chunk;
  std::uint32_t index = 0;
  const auto ticks = static_cast<std::uint64_t>(seconds * 1000);
  TickInput in;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    in.pose = f.next(s.pathway(), 0.001);
    chunk.push_back(make_tick_record(in, s.step(in)));
    if (chunk.size() == 1000 || k + 1 == ticks) {
      file += encode_chunk(index++, chunk, 100, 15);
      chunk.clear();
    }
  }
  file += encode_footer(index, ticks, s.state_hash());
  return file;
}

void BM_Replay60s(benchmark::State& st) {
  const InputKind kind = st.range(1) ? InputKind::HandTarget : InputKind::ToolPose;
  const std::string file = recording(static_cast<int>(st.range(0)), Method::DFC6, kind, 60.0);
  std::uint64_t ticks = 0;
  for (auto _ : st) {
    const ReplayOutcome r = replay_session(file, "bench");
    if (r.divergence || !r.complete) st.SkipWithError("the replay diverged");
    ticks += r.ticks;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(ticks));
  st.counters["ticks_per_s"] = benchmark::Counter(static_cast<double>(ticks), benchmark::Counter::kIsRate);
  st.counters["x_real_time"] = benchmark::Counter(static_cast<double>(ticks) / 1000.0, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Replay60s)->Args({1, 0})->Args({2, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

// Decoding alone (reader, no simulation).
void BM_Decode60s(benchmark::State& st) {
  const std::string file = recording(2, Method::DFC6, InputKind::ToolPose, 60.0);
  for (auto _ : st) {
    const ReplayContents c = read_replay(file, "bench");
    benchmark::DoNotOptimize(c.inputs.data());
  }
  st.SetItemsProcessed(st.iterations() * 60000);
}
BENCHMARK(BM_Decode60s)->Unit(benchmark::kMillisecond);

// Encoded size of 10 minutes at 1 kHz (the limit is 20 MB), as a counter.
void BM_Size10min(benchmark::State& st) {
  std::string file;
  for (auto _ : st) file = recording(static_cast<int>(st.range(0)), Method::DFC6, InputKind::ToolPose, 600.0);
  st.counters["MB_per_10min"] = static_cast<double>(file.size()) / 1e6;
}
BENCHMARK(BM_Size10min)->Arg(2)->Arg(5)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
BENCHMARK_MAIN();
