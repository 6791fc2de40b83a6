// Speed of the whole session step (wire walk, closest point, constraint, Bullet collision, rules,
// metrics): median and 99th percentile of single ticks, and ticks per second of a headless run.
// Run: build/release/bin/bench_session --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "steadyhand/engine/assets.hpp"
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/headless_run.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/rng.hpp"
#include "steadyhand/engine/session.hpp"
#include "steadyhand/engine/target_pose.hpp"
#include "steadyhand/engine/tick_work.hpp"
#include "steadyhand/engine/walk.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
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

// The follower's poses over `ticks` ticks of a session of `c`, recorded first so that the timed
// loops time the session alone.
std::vector<Pose> follower_inputs(const SessionConfig& c, int ticks) {
  std::vector<Pose> inputs;
  Session probe(c);
  PathFollower f(FollowerSettings{}, 1);
  for (int k = 0; k < ticks; ++k) inputs.push_back(f.next(probe.pathway(), 0.001)), probe.step({inputs.back(), 0, {}});
  return inputs;
}

// Times every tick of a 20 s follower session one by one; reports median and p99 in µs.
// Arguments: pathway, segments (0: the pathway's), hash interval (Session::set_hash_interval:
// 1 hashes every tick; 100 hashes the keyframe ticks of a recording, as the game's haptic thread
// and the study do).
void BM_SessionTick(benchmark::State& st) {
  const SessionConfig c = config(static_cast<int>(st.range(0)), Method::DFC6, static_cast<int>(st.range(1)));
  const auto hash_interval = static_cast<std::uint32_t>(st.range(2));
  constexpr int kTicks = 20000;
  const std::vector<Pose> inputs = follower_inputs(c, kTicks);
  std::vector<double> us(kTicks);
  std::vector<double> all_median, all_p99;
  // The mean work of a tick (tick_work.hpp), from the last repetition.
  double samples = 0, query_segments = 0, broadphase = 0, tested = 0, pairs = 0;
  for (auto _ : st) {
    Session s(c);
    s.set_hash_interval(hash_interval);
    samples = query_segments = broadphase = tested = pairs = 0;
    for (int k = 0; k < kTicks; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const TickOutput& o = s.step({inputs[static_cast<std::size_t>(k)], 0, {}});
      benchmark::DoNotOptimize(o);
      const auto t1 = std::chrono::steady_clock::now();
      us[static_cast<std::size_t>(k)] = std::chrono::duration<double, std::micro>(t1 - t0).count();
      samples += o.work.samples, query_segments += o.work.query.segments, broadphase += o.work.broadphase_points;
      tested += o.work.tested_segments, pairs += o.work.narrowphase_pairs;
    }
    std::sort(us.begin(), us.end());
    all_median.push_back(us[kTicks / 2]);
    all_p99.push_back(us[kTicks * 99 / 100]);
  }
  std::sort(all_median.begin(), all_median.end());
  std::sort(all_p99.begin(), all_p99.end());
  st.counters["tick_median_us"] = all_median[all_median.size() / 2];
  st.counters["tick_p99_us"] = all_p99[all_p99.size() / 2];
  st.counters["samples"] = samples / kTicks;
  st.counters["query_segments"] = query_segments / kTicks;
  st.counters["broadphase_points"] = broadphase / kTicks;
  st.counters["tested_segments"] = tested / kTicks;
  st.counters["narrowphase_pairs"] = pairs / kTicks;
  st.SetItemsProcessed(st.iterations() * kTicks);
}
BENCHMARK(BM_SessionTick)
    ->Args({1, 0, 1})
    ->Args({1, 0, 100})
    ->Args({2, 0, 1})
    ->Args({3, 1000, 1})
    ->Args({3, 1000, 100})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// The stages of a tick, timed one by one: the session step's own calls, in its order, on objects of
// its own (a walk, a pathway, a constraint, a collider) fed the follower's poses. Reports each
// stage's median in µs; `clock` is the cost of one reading of the clock, included in each. `whole`
// is not the session's: the rest of the centreline and its arc lengths, as a scripted participant
// asks for them every tick (Centreline::arc_lengths).
void BM_TickStages(benchmark::State& st) {
  const SessionConfig c = config(static_cast<int>(st.range(0)), Method::DFC6, static_cast<int>(st.range(1)));
  constexpr int kTicks = 20000;
  const std::vector<Pose> inputs = follower_inputs(c, kTicks);
  enum Stage { kWalk, kPieces, kNearest, kTangent, kConstraint, kRuns, kCollide, kHash, kWhole, kClock, kStages };
  static constexpr std::array<const char*, kStages> kNames = {"walk_us",       "pieces_us", "nearest_us", "tangent_us",
                                                              "constraint_us", "runs_us",   "collide_us", "hash_us",
                                                              "whole_us",      "clock_us"};
  std::array<std::vector<double>, kStages> us;
  for (auto& v : us) v.resize(kTicks);
  for (auto _ : st) {
    PathwaySpec spec = c.pathway;
    spec.walk.seed = Rng::derive(c.seed, spec.walk.seed);
    Pathway pathway(spec);
    BoundedWalk walk(spec.points, spec.walk);
    Centreline line(static_cast<int>(spec.points.size()), spec.segments, spec.tension);
    line.update(walk.points());
    const DfcModel model = DfcModel::make(c.method, c.params);
    DfcState dfc;
    RingWireCollider collider(c.collision, pathway.centreline_points());
    std::vector<WireRun> runs(static_cast<std::size_t>(line.run_capacity()));
    for (int k = 0; k < kTicks; ++k) {
      using clock = std::chrono::steady_clock;
      std::array<clock::time_point, kStages + 1> t;
      Pose tool = inputs[static_cast<std::size_t>(k)];
      tool.q.normalize();
      t[0] = clock::now();
      walk.step(0.001);
      t[1] = clock::now();
      line.update(walk.points());
      t[2] = clock::now();
      ClosestPoint cp = line.nearest(tool.p);
      t[3] = clock::now();
      pathway.step(0.001);  // for tangent_at over the same walked points (untimed)
      const auto t3b = clock::now();
      cp.tangent = pathway.tangent_at(cp);
      t[4] = clock::now();
      benchmark::DoNotOptimize(dfc_step(model, dfc, tool, target_pose(cp, tool.q)));
      t[5] = clock::now();
      const int n = line.runs_near(tool.p, collider.reach(), runs);
      t[6] = clock::now();
      benchmark::DoNotOptimize(
          collider.query(std::span<const WireRun>(runs.data(), static_cast<std::size_t>(n)), tool, cp.segment));
      t[7] = clock::now();
      benchmark::DoNotOptimize(pathway.state_hash());
      t[8] = clock::now();
      // Not the session's: the whole wire's arc lengths, which a scripted participant asks for.
      benchmark::DoNotOptimize(line.arc_lengths().back());
      t[9] = clock::now();
      t[10] = clock::now();
      for (int i = 0; i < kStages; ++i) {
        const auto from = i == kTangent ? t3b : t[static_cast<std::size_t>(i)];
        us[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] =
            std::chrono::duration<double, std::micro>(t[static_cast<std::size_t>(i) + 1] - from).count();
      }
    }
  }
  for (int i = 0; i < kStages; ++i) {
    auto& v = us[static_cast<std::size_t>(i)];
    std::nth_element(v.begin(), v.begin() + kTicks / 2, v.end());
    st.counters[kNames[static_cast<std::size_t>(i)]] = v[kTicks / 2];
  }
}
BENCHMARK(BM_TickStages)->Args({1, 0})->Args({3, 1000})->Unit(benchmark::kMillisecond)->Iterations(1);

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
    benchmark::DoNotOptimize(r.state_hash);
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(ticks));
}
BENCHMARK(BM_HeadlessRun)->Unit(benchmark::kMillisecond);

// The walk's normals, one tick's worth for range(0) control points, in each build this CPU has
// (Rng::Build, range(1)): the draws (Rng::polar_draws, three a point) and their finishes
// (Rng::polar_normals) apart. Each build gives the same bits (tests/engine/test_rng.cpp).
void BM_WalkNormals(benchmark::State& st, bool finishes) {
  const auto k = static_cast<int>(st.range(0));
  const auto build = static_cast<Rng::Build>(st.range(1));
  if (!Rng::has_build(build)) {
    st.SkipWithError("this CPU lacks the build");
    return;
  }
  st.SetLabel(Rng::build_name(build));
  std::vector<Rng> gens;
  for (int i = 0; i < k; ++i) gens.emplace_back(Rng::derive(1, static_cast<std::uint64_t>(i)));
  const auto n = static_cast<std::size_t>(3 * k);
  std::vector<double> u(n), s(n), out(n);
  Rng::polar_draws(build, gens.data(), k, 3, u.data(), s.data());
  for (auto _ : st) {
    if (finishes) {
      Rng::polar_normals(build, u.data(), s.data(), out.data(), static_cast<int>(n));
      benchmark::DoNotOptimize(out.data());
    } else {
      Rng::polar_draws(build, gens.data(), k, 3, u.data(), s.data());
      benchmark::DoNotOptimize(u.data());
      benchmark::DoNotOptimize(s.data());
    }
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK_CAPTURE(BM_WalkNormals, draws, false)->ArgsProduct({{9, 200}, {0, 1, 2, 3}})->Unit(benchmark::kNanosecond);
BENCHMARK_CAPTURE(BM_WalkNormals, finishes, true)->ArgsProduct({{9, 200}, {0, 1, 2, 3}})->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
