#pragma once
/// Geometry of the ring (a torus) and of its polygonal approximation by capsule chords.
/// Units: mm, rad.
///
/// The ring is the torus swept by a sphere of radius `tube` along the circle of radius `major`
/// in the tool xy-plane, centred on the tool origin. Bullet sees it as `chords` capsules of the
/// same radius whose core segments join points on a slightly larger circle of radius
/// chord_circle_radius(), chosen so the chord polygon lies in the annulus
/// [major − d, major + d] with d = chord_deviation_bound(). Because both surfaces are swept by the
/// same sphere, the capsule surface lies within d of the true torus surface (Hausdorff distance),
/// so every distance measured against the capsules is within d of the torus distance.
#include <steadyhand/constraints/types.hpp>

namespace sh {

/// Radius (mm) of the circle through the chord end points: 2 R / (1 + cos(π/K)). The polygon's
/// vertices then sit d outside the true circle and its chord midpoints d inside it.
double chord_circle_radius(double major_radius, int chords) noexcept;

/// Worst-case distance (mm) between the capsule-chord ring and the true torus: R tan²(π / 2K).
/// With R = 8.5 mm: 0.0365 mm for K = 24, 0.0205 mm for K = 32.
double chord_deviation_bound(double major_radius, int chords) noexcept;

/// Smallest chord count K ≥ 3 whose chord_deviation_bound() is ≤ tolerance (mm, > 0).
int min_chord_count(double major_radius, double tolerance) noexcept;

/// Core segment of chord k (0 ≤ k < K) in the tool frame, from angle 2πk/K to 2π(k+1)/K.
struct ChordSegment {
  Vec3 a;
  Vec3 b;
};
ChordSegment chord_segment(double major_radius, int chords, int k) noexcept;

}  // namespace sh
