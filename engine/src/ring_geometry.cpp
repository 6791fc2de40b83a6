#include "steadyhand/engine/ring_geometry.hpp"

#include <cmath>
#include <numbers>

namespace sh {

double chord_circle_radius(double major_radius, int chords) noexcept {
  const double half_angle = std::numbers::pi / static_cast<double>(chords);
  return 2.0 * major_radius / (1.0 + std::cos(half_angle));
}

double chord_deviation_bound(double major_radius, int chords) noexcept {
  const double t = std::tan(std::numbers::pi / (2.0 * static_cast<double>(chords)));
  return major_radius * t * t;
}

int min_chord_count(double major_radius, double tolerance) noexcept {
  int k = 3;
  while (chord_deviation_bound(major_radius, k) > tolerance && k < (1 << 20)) ++k;
  return k;
}

ChordSegment chord_segment(double major_radius, int chords, int k) noexcept {
  const double rc = chord_circle_radius(major_radius, chords);
  const double step = 2.0 * std::numbers::pi / static_cast<double>(chords);
  const double t0 = step * static_cast<double>(k);
  const double t1 = step * static_cast<double>(k + 1);
  return {Vec3(rc * std::cos(t0), rc * std::sin(t0), 0.0), Vec3(rc * std::cos(t1), rc * std::sin(t1), 0.0)};
}

}  // namespace sh
