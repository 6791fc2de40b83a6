#include "steadyhand/engine/walk.hpp"
#include "steadyhand/base/errors.hpp"

#include <cmath>

namespace sh {

namespace {

Vec3 normalized_or(const Vec3& v, const Vec3& fallback) noexcept {
  const double n = std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z());
  return n > 0.0 ? Vec3(v.x() / n, v.y() / n, v.z() / n) : fallback;
}

Vec3 random_unit(Rng& r) noexcept {
  for (;;) {
    const Vec3 g(r.normal(), r.normal(), r.normal());
    const double n2 = g.x() * g.x() + g.y() * g.y() + g.z() * g.z();
    if (n2 > 1e-12) return normalized_or(g, Vec3::UnitX());
  }
}

}  // namespace

BoundedWalk::BoundedWalk(std::span<const Vec3> rest, const WalkParams& params)
    : params_(params), rest_(rest.begin(), rest.end()) {
  if (rest_.empty()) throw InputError("BoundedWalk: no control points");
  for (const double v : {params.speed_mm_s, params.bound_mm, params.turn_rate})
    if (!std::isfinite(v) || v < 0.0)
      throw InputError("BoundedWalk: speed_mm_s, bound_mm and turn_rate must be finite and >= 0");
  const std::size_t k = rest_.size();
  state_.offset.assign(k, Vec3::Zero());
  state_.points = rest_;
  state_.direction.reserve(k);
  state_.rng.reserve(k);
  for (std::size_t i = 0; i < k; ++i) {
    state_.rng.emplace_back(Rng::derive(params.seed, i));
    state_.direction.push_back(random_unit(state_.rng.back()));
  }
}

void BoundedWalk::step(double dt) noexcept {
  if (!(dt > 0.0)) return;
  const double b = params_.bound_mm;
  const double ds = params_.speed_mm_s * dt;
  const double sigma = params_.turn_rate * std::sqrt(dt);
  for (std::size_t i = 0; i < rest_.size(); ++i) {
    Vec3& d = state_.direction[i];
    Vec3& o = state_.offset[i];
    Rng& r = state_.rng[i];
    // Rotational diffusion: a Gaussian kick perpendicular to d, then back onto the sphere. The
    // normals are drawn even when sigma = 0 so that the stream does not depend on turn_rate.
    Vec3 g(r.normal(), r.normal(), r.normal());
    const double along = g.x() * d.x() + g.y() * d.y() + g.z() * d.z();
    g -= along * d;
    d = normalized_or(d + sigma * g, d);
    o += ds * d;
    // Specular reflection off the box walls: mirror the overshoot and the direction component.
    for (int a = 0; a < 3; ++a) {
      if (o[a] > b) {
        o[a] = 2.0 * b - o[a];
        d[a] = -std::abs(d[a]);
      } else if (o[a] < -b) {
        o[a] = -2.0 * b - o[a];
        d[a] = std::abs(d[a]);
      }
      // A step longer than the box is wide (or bound 0) could overshoot again: clamp.
      if (o[a] > b) o[a] = b;
      if (o[a] < -b) o[a] = -b;
    }
    state_.points[i] = rest_[i] + o;
  }
  state_.time_s += dt;
}

}  // namespace sh
