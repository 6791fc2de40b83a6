// Headless replay speed: a 60 s follower session (recorded in memory, 1000-tick chunks) decoded
// and re-simulated with every hash checked. Reports ticks per second and the multiple of real
// time (1 kHz); the target is >= 100x. Also the encoded size of 10 minutes at 1 kHz, and the bytes
// per tick of a W5D-like input (the follower's tool pose rounded to float32, as a W5D delivers it)
// and of a hand-target input (full doubles), in the current format and in version 2.
// Run: build/release/bin/bench_replay --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "steadyhand/engine/assets.hpp"
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/rng.hpp"
#include "steadyhand/engine/run_loop.hpp"
#include "steadyhand/replays/crc32c.hpp"
#include "steadyhand/replays/driver.hpp"
#include "steadyhand/replays/format.hpp"
#include "steadyhand/replays/header.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

namespace {

using namespace sh;

// v rounded to float32. Not inlined: GCC 12's vectoriser folds a pair of adjacent
// double → float → double round trips (in an Eigen constructor) into no rounding at all.
[[gnu::noinline]] double to_float32(double v) { return static_cast<double>(static_cast<float>(v)); }

// How the follower's pose would come from a W5D (devices/w5d, W5dDevice::pose_from): the wire
// carries float32, so the position is float32 in every coordinate; `whole` also rounds the
// quaternion (what a recording of float32 tool poses holds), otherwise the orientation is, as in
// the device, the quaternion of the float32 rotation matrix, computed in doubles and rounded to
// float32 (the device's precision).
Pose as_from_w5d(const Pose& p, bool whole) {
  Pose out;
  out.p = Vec3(to_float32(p.p.x()), to_float32(p.p.y()), to_float32(p.p.z()));
  if (whole) {
    out.q = Quat(to_float32(p.q.w()), to_float32(p.q.x()), to_float32(p.q.y()), to_float32(p.q.z()));
    return out;
  }
  Eigen::Matrix3d m = p.q.toRotationMatrix();
  for (int i = 0; i < 9; ++i) m.data()[i] = to_float32(m.data()[i]);
  const Quat q = (Quat(m).normalized() * Quat::Identity()).normalized();
  out.q = Quat(to_float32(q.w()), to_float32(q.x()), to_float32(q.y()), to_float32(q.z()));
  return out;
}

// p on the grid of a scripted participant's hand target (devices' quantise_hand_target: 2⁻¹⁰ mm,
// 2⁻²¹ for the quaternion's components), which this library-level benchmark cannot link.
Pose on_participant_grid(const Pose& p) {
  const auto on = [](double v, double steps) { return std::round(v * steps) / steps + 0.0; };
  Pose out;
  for (int i = 0; i < 3; ++i) out.p[i] = on(p.p[i], 1024.0);
  out.q = Quat(on(p.q.w(), 2097152.0), on(p.q.x(), 2097152.0), on(p.q.y(), 2097152.0), on(p.q.z(), 2097152.0));
  return out;
}

// What the recorded input is: the follower's pose as it is, as a W5D would deliver it, or on a
// scripted participant's grid.
enum class Source { Doubles, Float32, W5dMatrix, Grid };

// A replay file of `seconds` of the follower on `pathway`, built in memory with the writer's
// encoding (of `version`), its poses from `source`.
std::string recording(int pathway, Method m, InputKind kind, double seconds, Source source = Source::Doubles,
                      std::uint16_t version = kReplayFormatVersion) {
  ReplayHeader h;
  h.config.pathway = load_pathway_spec(builtin_pathway_path(pathway, sh::assets_dir()));
  h.config.method = m;
  h.config.input = kind;
  h.config.rules.timeout_s = 1e9;
  h.device = "follower";
  h.program_version = "bench";
  h.format_version = version;
  const std::string json = replay_header_json(h);
  std::string file = encode_file_header("bench", static_cast<std::uint32_t>(json.size()), crc32c(json), version) + json;
  Session s(h.config);
  PathFollower f(FollowerSettings{}, follower_seed(1));
  std::vector<TickRecord> chunk;
  std::uint32_t index = 0;
  const auto ticks = static_cast<std::uint64_t>(seconds * 1000);
  TickInput in;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    in.pose = f.next(s.pathway(), 0.001);
    if (source == Source::Grid)
      in.pose = on_participant_grid(in.pose);
    else if (source != Source::Doubles)
      in.pose = as_from_w5d(in.pose, source == Source::Float32);
    chunk.push_back(make_tick_record(in, s.step(in)));
    if (chunk.size() == 1000 || k + 1 == ticks) {
      file += encode_chunk(index++, chunk, 100, 15, version);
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
    ticks += r.run.ticks;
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

// Encoding alone (the writer's work, no simulation): the 60 chunks of 1000 ticks of a 60 s session
// on pathway 2, of poses as they are (0), from a W5D (1) or on a participant's grid (2, what a
// study writes), at zstd level range(1) (the game's recordings take 15, the study's 3). Items are
// ticks.
void BM_Encode60s(benchmark::State& st) {
  static constexpr Source kSources[] = {Source::Doubles, Source::W5dMatrix, Source::Grid};
  const Source source = kSources[static_cast<std::size_t>(st.range(0))];
  const int level = static_cast<int>(st.range(1));
  SessionConfig c;
  c.pathway = load_pathway_spec(builtin_pathway_path(2, sh::assets_dir()));
  c.input = source == Source::Grid ? InputKind::HandTarget : InputKind::ToolPose;
  c.rules.timeout_s = 1e9;
  Session s(c);
  PathFollower f(FollowerSettings{}, follower_seed(1));
  std::vector<std::vector<TickRecord>> chunks(60);
  TickInput in;
  for (auto& chunk : chunks)
    for (int k = 0; k < 1000; ++k) {
      in.pose = f.next(s.pathway(), 0.001);
      if (source == Source::Grid)
        in.pose = on_participant_grid(in.pose);
      else if (source != Source::Doubles)
        in.pose = as_from_w5d(in.pose, false);
      chunk.push_back(make_tick_record(in, s.step(in)));
    }
  std::size_t bytes = 0;
  for (auto _ : st) {
    bytes = 0;
    std::uint32_t index = 0;
    for (const auto& chunk : chunks) bytes += encode_chunk(index++, chunk, 100, level, kReplayFormatVersion).size();
  }
  st.SetItemsProcessed(st.iterations() * 60000);
  st.counters["B_per_tick"] = static_cast<double>(bytes) / 60000.0;
}
BENCHMARK(BM_Encode60s)->Args({0, 15})->Args({1, 15})->Args({2, 3})->Args({2, 15})->Unit(benchmark::kMillisecond);

// Encoded size of 10 minutes at 1 kHz (the limit is 20 MB), as a counter.
void BM_Size10min(benchmark::State& st) {
  std::string file;
  for (auto _ : st) file = recording(static_cast<int>(st.range(0)), Method::DFC6, InputKind::ToolPose, 600.0);
  st.counters["MB_per_10min"] = static_cast<double>(file.size()) / 1e6;
}
BENCHMARK(BM_Size10min)->Arg(2)->Arg(5)->Unit(benchmark::kSecond)->Iterations(1);

// Bytes per tick of 60 s on pathway 2, as counters, in the current format (v4) and in version 2
// (v2), and their ratio: arg 0 = a W5D-like tool pose with every coordinate float32; 1 = the
// tool pose as W5dDevice makes it (float32 position, the quaternion of a float32 matrix rounded
// to float32); 2 = a hand target of full doubles. A size, not a time: the same on every machine.
void BM_BytesPerTick(benchmark::State& st) {
  static constexpr Source kSources[] = {Source::Float32, Source::W5dMatrix, Source::Doubles};
  static constexpr const char* kLabels[] = {"tool pose, float32 (W5D-like)", "tool pose, W5D position + matrix",
                                            "hand target, doubles"};
  const auto arg = static_cast<std::size_t>(st.range(0));
  const InputKind kind = kSources[arg] == Source::Doubles ? InputKind::HandTarget : InputKind::ToolPose;
  std::string now, v2;
  for (auto _ : st) {
    now = recording(2, Method::DFC6, kind, 60.0, kSources[arg]);
    v2 = recording(2, Method::DFC6, kind, 60.0, kSources[arg], 2);
  }
  st.SetLabel(kLabels[arg]);
  st.counters["B_per_tick_v4"] = static_cast<double>(now.size()) / 60000.0;
  st.counters["B_per_tick_v2"] = static_cast<double>(v2.size()) / 60000.0;
  st.counters["v2_over_v4"] = static_cast<double>(v2.size()) / static_cast<double>(now.size());
}
BENCHMARK(BM_BytesPerTick)->DenseRange(0, 2)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
BENCHMARK_MAIN();
