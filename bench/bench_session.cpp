// Speed of the whole session step (wire walk, closest point, constraint, Bullet collision, rules,
// metrics): median and 99th percentile of single ticks, and ticks per second of a headless run.
// Run: build/release/bin/bench_session --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "steadyhand/engine/assets.hpp"
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/headless_run.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/session.hpp"
#include "steadyhand/engine/tick_work.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

namespace {

using namespace sh;

SessionConfig config(int pathway, Method m, int segments) {
  SessionConfig c;
  c.pathway = load_pathway_spec(builtin_pathway_path(pathway, sh::assets_dir()));
  if (segments > 0) c.pathway.segments = segments;
  c.method = m;
  c.rules.timeout_s = 1e9;
  return c;
}

// Times every tick of a 20 s follower session one by one; reports median and p99 in µs.
void BM_SessionTick(benchmark::State& st) {
  const SessionConfig c = config(static_cast<int>(st.range(0)), Method::DFC6, static_cast<int>(st.range(1)));
  constexpr int kTicks = 20000;
  std::vector<Pose> inputs;
  {
    Session probe(c);
    PathFollower f(FollowerSettings{}, 1);
    for (int k = 0; k < kTicks; ++k)
      inputs.push_back(f.next(probe.pathway(), 0.001)), probe.step({inputs.back(), 0, {}});
  }
  std::vector<double> us(kTicks);
  std::vector<double> all_median, all_p99;
  for (auto _ : st) {
    Session s(c);
    for (int k = 0; k < kTicks; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(s.step({inputs[static_cast<std::size_t>(k)], 0, {}}));
      const auto t1 = std::chrono::steady_clock::now();
      us[static_cast<std::size_t>(k)] = std::chrono::duration<double, std::micro>(t1 - t0).count();
    }
    std::sort(us.begin(), us.end());
    all_median.push_back(us[kTicks / 2]);
    all_p99.push_back(us[kTicks * 99 / 100]);
  }
  std::sort(all_median.begin(), all_median.end());
  std::sort(all_p99.begin(), all_p99.end());
  st.counters["tick_median_us"] = all_median[all_median.size() / 2];
  st.counters["tick_p99_us"] = all_p99[all_p99.size() / 2];
  st.SetItemsProcessed(st.iterations() * kTicks);
}
BENCHMARK(BM_SessionTick)->Args({1, 0})->Args({2, 0})->Args({3, 1000})->Unit(benchmark::kMillisecond)->Iterations(3);

// The most work a tick can do (tick_work.hpp): a ring 1 mm from a pathway folded over itself, of
// range(0) control points and range(1) segments, where the query prunes nothing and the collider
// reaches its caps. At the pathway limits this is the slowest tick any accepted pathway can take.
void BM_WorstCaseTick(benchmark::State& st) {
  SessionConfig c;
  c.pathway = folded_pathway(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
  c.rules.timeout_s = 1e9;
  const int ticks = 2000;
  std::vector<double> us(static_cast<std::size_t>(ticks));
  std::vector<double> all_median, all_p99;
  TickWork work;
  for (auto _ : st) {
    Session s(c);
    for (int k = 0; k < ticks; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(s.step({Pose{}, 0, {}}));
      const auto t1 = std::chrono::steady_clock::now();
      us[static_cast<std::size_t>(k)] = std::chrono::duration<double, std::micro>(t1 - t0).count();
    }
    work = s.last().work;
    std::sort(us.begin(), us.end());
    all_median.push_back(us[static_cast<std::size_t>(ticks / 2)]);
    all_p99.push_back(us[static_cast<std::size_t>(ticks * 99 / 100)]);
  }
  std::sort(all_median.begin(), all_median.end());
  std::sort(all_p99.begin(), all_p99.end());
  st.counters["tick_median_us"] = all_median[all_median.size() / 2];
  st.counters["tick_p99_us"] = all_p99[all_p99.size() / 2];
  st.counters["query_segments"] = work.query.segments;
  st.counters["narrowphase_pairs"] = work.narrowphase_pairs;
  st.SetItemsProcessed(st.iterations() * ticks);
}
BENCHMARK(BM_WorstCaseTick)
    ->Args({kMaxPathwayPoints, kMaxPathwaySegments})
    ->Args({kMaxPathwayPoints, 240})
    ->Args({4, kMaxPathwaySegments})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// `steadyhand run` end to end: ticks per second as items per second.
void BM_HeadlessRun(benchmark::State& st) {
  RunOptions o;
  o.session = config(1, Method::DFC6, 0);
  o.duration_s = 10.0;
  std::uint64_t ticks = 0;
  for (auto _ : st) {
    const RunResult r = run_headless(o);
    ticks += r.ticks;
    benchmark::DoNotOptimize(r.final_state_hash);
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(ticks));
}
BENCHMARK(BM_HeadlessRun)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
