// Ring–wire collision per tick: update_wire + query with the ring threaded near a deforming
// wire, at 400 and 1000 segments; and query alone.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include <steadyhand/engine/collision.hpp>

namespace {

using sh::Vec3;

constexpr int kFrames = 64;

// A 300 mm pathway (sine in y, slower sine in z) whose shape wobbles from frame to frame.
std::vector<std::vector<Vec3>> deforming_wire(int segments) {
  std::vector<std::vector<Vec3>> frames(kFrames);
  for (int f = 0; f < kFrames; ++f) {
    const double w = 0.05 * std::sin(2.0 * 3.141592653589793 * f / kFrames);
    for (int i = 0; i <= segments; ++i) {
      const double x = -150.0 + 300.0 * i / segments;
      frames[static_cast<std::size_t>(f)].emplace_back(x, 30.0 * std::sin(x / 25.0) * (1.0 + w),
                                                       10.0 * std::sin(x / 40.0 + w));
    }
  }
  return frames;
}

// Ring threaded on the wire near x = 10, its axis along the local tangent, centre 2 mm off the
// centreline (separation about 1 mm), drifting a little from tick to tick.
std::vector<sh::Pose> threaded_poses(const std::vector<Vec3>& wire, int segments, double offset) {
  std::vector<sh::Pose> poses(kFrames);
  const int i = segments * 160 / 300;
  const Vec3 tangent = (wire[static_cast<std::size_t>(i) + 1] - wire[static_cast<std::size_t>(i)]).normalized();
  const Vec3 side = tangent.cross(Vec3::UnitZ()).normalized();
  for (int f = 0; f < kFrames; ++f) {
    sh::Pose& p = poses[static_cast<std::size_t>(f)];
    p.q = sh::Quat::FromTwoVectors(Vec3::UnitZ(), tangent);
    p.p = wire[static_cast<std::size_t>(i)] + (offset + 0.2 * std::sin(0.3 * f)) * side;
  }
  return poses;
}

// One tick of the collider: with update, the wire moves to the frame's shape first (the game's
// case); without, only the query. offset_mm: the ring's distance from the centreline (0: ring
// centred on the wire, every chord equally near — the midphase's worst case).
void BM_Collision(benchmark::State& state, bool update, double offset_mm) {
  const int n = static_cast<int>(state.range(0));
  const auto frames = deforming_wire(n);
  const auto poses = threaded_poses(frames[0], n, offset_mm);
  sh::RingWireCollider col(sh::CollisionSettings{}, frames[0]);
  std::size_t f = 0;
  for (auto _ : state) {
    const sh::ContactResult r = update ? col.step(frames[f], poses[f]) : col.query(poses[f]);
    benchmark::DoNotOptimize(r.separation);
    f = (f + 1) % kFrames;
  }
  const sh::CollisionQueryStats st = col.last_query_stats();
  state.counters["candidates"] = st.candidate_segments;
  state.counters["tested"] = st.tested_segments;
  state.counters["pairs"] = st.narrowphase_pairs;
}

}  // namespace

BENCHMARK_CAPTURE(BM_Collision, UpdateAndQuery, true, 2.0)->Arg(400)->Arg(1000);
BENCHMARK_CAPTURE(BM_Collision, QueryOnly, false, 2.0)->Arg(400)->Arg(1000);
BENCHMARK_CAPTURE(BM_Collision, UpdateAndQueryCentred, true, 0.0)->Arg(400)->Arg(1000);
BENCHMARK_MAIN();
