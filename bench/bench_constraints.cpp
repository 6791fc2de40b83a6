// Speed of the constraint core: the DFC6 6-DOF step (and DFC6C's, at most 1.5x DFC6's) and each projection.
// Run: build/release/bin/bench_constraints --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include "steadyhand/constraints/cone.hpp"
#include "steadyhand/constraints/coupled.hpp"
#include "steadyhand/constraints/dfc.hpp"
#include "steadyhand/constraints/so3.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

namespace {

using namespace sh;

// A precomputed trajectory so the benchmark measures the step, not the input generation.
struct Trajectory {
  std::vector<Pose> tool, target;
  explicit Trajectory(int n) {
    for (int k = 0; k < n; ++k) {
      const double t = k * 0.001;
      Pose x, g;
      g.p = Vec3(20 * t, 5 * std::sin(1.3 * t), 0);
      x.p = g.p + Vec3(3 * std::cos(2.1 * t), 3 * std::sin(2.1 * t), std::sin(3.7 * t));
      g.q = exp_map(Vec3(0, 0.2 * t, 0.05));
      x.q = exp_map(Vec3(0.3 * std::sin(1.7 * t), 0.25 * std::sin(2.3 * t), 0.1)) * g.q;
      tool.push_back(x);
      target.push_back(g);
    }
  }
};

void BM_DfcStep(benchmark::State& st, Method m) {
  const Trajectory tr(4096);
  const DfcModel model = DfcModel::make(m);
  DfcState s;
  std::size_t k = 0;
  for (auto _ : st) {
    const DfcOutput o = dfc_step(model, s, tr.tool[k], tr.target[k]);
    benchmark::DoNotOptimize(o);
    k = (k + 1) & 4095;
  }
}
BENCHMARK_CAPTURE(BM_DfcStep, DFC6, Method::DFC6);
BENCHMARK_CAPTURE(BM_DfcStep, DFC6C, Method::DFC6C);
BENCHMARK_CAPTURE(BM_DfcStep, FC6, Method::FC6);
BENCHMARK_CAPTURE(BM_DfcStep, DFC3T, Method::DFC3T);
BENCHMARK_CAPTURE(BM_DfcStep, UC, Method::UC);

// Inputs that hit every branch of the projection in turn.
std::vector<Vec3> candidates() {
  std::vector<Vec3> v;
  for (int i = 0; i < 1024; ++i) {
    const double a = i * 0.0061, b = i * 0.017;
    v.emplace_back(4 * std::sin(a) * std::cos(b), 4 * std::sin(a) * std::sin(b), 4 * std::cos(a));
  }
  return v;
}

void BM_ProjectCone(benchmark::State& st) {
  const auto zc = candidates();
  const Vec3 p(0.3, -0.2, 1.0);
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(project_cone(zc[k], p, 0.4, 3.0));
    k = (k + 1) & 1023;
  }
}
BENCHMARK(BM_ProjectCone);

// DFC6C's projection where its wedge is always active (the coupled branch: its worst case).
void BM_ProjectCoupledActive(benchmark::State& st) {
  const auto zc = candidates();
  CoupledSet set;
  set.p_t = Vec3(0.3, -0.2, 1.0);
  set.p_r = Vec3(0.05, 0.1, -0.02);
  set.cone = ConeAngle::of(0.4);
  set.coupling = 0.2;
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(project_coupled(zc[k], Vec3::Zero(), set));
    k = (k + 1) & 1023;
  }
}
BENCHMARK(BM_ProjectCoupledActive);

void BM_ClampBall(benchmark::State& st) {
  const auto zc = candidates();
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(clamp_ball(zc[k], 3.0));
    k = (k + 1) & 1023;
  }
}
BENCHMARK(BM_ClampBall);

void BM_RotationCandidate(benchmark::State& st) {
  const Quat dq = exp_map(Vec3(0.001, -0.002, 0.0005));
  Vec3 z(0.05, 0.02, -0.01);
  for (auto _ : st) {
    z = rotation_candidate(dq, z);
    benchmark::DoNotOptimize(z);
    if (z.norm() > 0.15) z *= 0.5;
  }
}
BENCHMARK(BM_RotationCandidate);

void BM_LogExp(benchmark::State& st) {
  Vec3 r(0.3, -0.2, 0.1);
  for (auto _ : st) {
    r = log_map(exp_map(r));
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_LogExp);

}  // namespace

BENCHMARK_MAIN();
