#include "steadyhand/engine/tick_work.hpp"

#include "steadyhand/engine/collision.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sh {

bool TickWork::within(const TickWork& b) const noexcept {
  return control_points <= b.control_points && samples <= b.samples && query.boxes <= b.query.boxes &&
         query.segments <= b.query.segments && broadphase_points <= b.broadphase_points &&
         tested_segments <= b.tested_segments && narrowphase_pairs <= b.narrowphase_pairs;
}

TickWork max_tick_work(int control_points, int segments, int chord_count) noexcept {
  TickWork w;
  w.control_points = std::max(control_points, 0);
  const int s = std::max(segments, 0);
  if (s == 0) return w;
  w.samples = s + 1;
  // The lazy centreline (Centreline): one group of segments per spline piece that starts one; the
  // closest-point query and the search for the collider's runs each look at every group's box
  // once, and each sample and segment at most once.
  const int groups = std::min(std::max(control_points, 2) - 1, s);
  w.query.boxes = 2 * groups;
  w.query.segments = s;
  w.broadphase_points = s;
  w.tested_segments = std::min(s, kMaxTestedSegments);
  w.narrowphase_pairs = w.tested_segments * std::max(chord_count, 0);
  return w;
}

PathwaySpec folded_pathway(int control_points, int segments, const CollisionSettings& ring) {
  PathwaySpec s;
  s.name = "folded";
  s.segments = segments;
  // A still walk: it draws its random numbers all the same, so it costs what a moving one does.
  s.walk.speed_mm_s = 0.0;
  // On the ring's core circle midway along chord 0, where the chord polygon's bound is 0 and the
  // nearest chord is still 0.04 mm away (for 24 chords): every segment is a candidate to test.
  const double major = ring.ring_inner_radius + ring.ring_tube_radius;
  const double half = std::numbers::pi / static_cast<double>(std::max(ring.chord_count, 3));
  s.points.assign(static_cast<std::size_t>(std::max(control_points, 4)),
                  Vec3(major * std::cos(half), major * std::sin(half), 0.0));
  return s;
}

}  // namespace sh
