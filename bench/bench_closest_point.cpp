// Closest point on a 1000-segment deformed centreline: the paper's exhaustive search against the
// AABB-tree query (identical answers). Queries: random points near the wire (cold, no hint), and a
// tool moving smoothly along the wire with the previous answer as the hint (the game's case).
#include "steadyhand/engine/closest_point.hpp"
#include "steadyhand/engine/pathway.hpp"
#include "steadyhand/engine/rng.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

namespace {

sh::Pathway make_pathway() {
  sh::PathwaySpec s;
  s.name = "bench";
  s.segments = 1000;
  s.points = {{0, 0, 0},     {30, 25, 10},  {60, -10, 25}, {90, 20, -5}, {120, -15, 15},
              {150, 25, 30}, {180, 0, -10}, {210, 20, 5},  {240, -5, 20}};
  s.walk.seed = 42;
  sh::Pathway p(s);
  for (int n = 0; n < 2000; ++n) p.step(1e-3);  // deformed by 2 s of walking
  return p;
}

// Points within a few mm of the wire (the ring's clearance is 3 mm), in random order.
std::vector<sh::Vec3> random_queries(const sh::Pathway& p, int n) {
  sh::Rng r(7);
  std::vector<sh::Vec3> q;
  const auto c = p.centreline_points();
  for (int i = 0; i < n; ++i)
    q.push_back(c[r.next_u64() % c.size()] + sh::Vec3(r.normal(), r.normal(), r.normal()) * 4.0);
  return q;
}

// A tool tracing the wire at ~100 mm/s sampled at 1 kHz, with 2 mm of wobble.
std::vector<sh::Vec3> tracking_queries(const sh::Pathway& p, int n) {
  sh::Rng r(8);
  std::vector<sh::Vec3> q;
  const auto c = p.centreline_points();
  for (int i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / n * (c.size() - 1);
    const std::size_t j = static_cast<std::size_t>(u);
    const sh::Vec3 on = c[j] + (u - j) * (c[std::min(j + 1, c.size() - 1)] - c[j]);
    q.push_back(on + sh::Vec3(r.normal(), r.normal(), r.normal()) * 2.0);
  }
  return q;
}

enum class Queries { Random, Tracking };
enum class Search { Exhaustive, Index };

// The paper's exhaustive search or the index, over random points (cold: no hint) or a tool
// moving along the wire (the index gets the previous answer as its hint, as in the game).
void BM_ClosestPoint(benchmark::State& st, Search search, Queries queries) {
  const sh::Pathway p = make_pathway();
  const auto q = queries == Queries::Random ? random_queries(p, 4096) : tracking_queries(p, 4096);
  sh::ClosestPointIndex index(static_cast<int>(p.centreline_points().size()));
  index.rebuild(p.centreline_points());
  std::size_t i = 0;
  int hint = -1;
  for (auto _ : st) {
    const sh::ClosestPoint cp = search == Search::Exhaustive
                                    ? sh::closest_point_exhaustive(p.centreline_points(), q[i])
                                    : index.query(q[i], queries == Queries::Tracking ? hint : -1);
    benchmark::DoNotOptimize(cp);
    hint = cp.segment;
    i = (i + 1) & 4095;
  }
}
BENCHMARK_CAPTURE(BM_ClosestPoint, Exhaustive, Search::Exhaustive, Queries::Random);
BENCHMARK_CAPTURE(BM_ClosestPoint, IndexCold, Search::Index, Queries::Random);
BENCHMARK_CAPTURE(BM_ClosestPoint, IndexTracking, Search::Index, Queries::Tracking);
BENCHMARK_CAPTURE(BM_ClosestPoint, ExhaustiveTracking, Search::Exhaustive, Queries::Tracking);

// The per-tick cost of the pathway itself with the whole centreline: walk, every sample, arc lengths.
void BM_PathwayStep1000(benchmark::State& st) {
  sh::Pathway p = make_pathway();
  for (auto _ : st) {
    p.step(1e-3);
    benchmark::DoNotOptimize(p.arc_lengths().data());
  }
}
BENCHMARK(BM_PathwayStep1000);

// What a session tick asks of the pathway: the walk and the closest point to a tool tracing the
// wire, sampling only the pieces near it (Pathway::nearest).
void BM_PathwayStepNearest1000(benchmark::State& st) {
  sh::Pathway p = make_pathway();
  const auto q = tracking_queries(p, 4096);
  std::size_t i = 0;
  for (auto _ : st) {
    p.step(1e-3);
    benchmark::DoNotOptimize(p.nearest(q[i]));
    i = (i + 1) & 4095;
  }
}
BENCHMARK(BM_PathwayStepNearest1000);

}  // namespace

BENCHMARK_MAIN();
