#include "steadyhand/engine/follower.hpp"
#include "steadyhand/base/errors.hpp"

#include "steadyhand/constraints/so3.hpp"
#include "steadyhand/engine/target_pose.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace sh {

void validate(const FollowerSettings& s) {
  const struct {
    const char* key;
    double v;
    bool positive;
  } f[] = {{"speed_mm_s", s.speed_mm_s, false},
           {"start_arc_mm", s.start_arc_mm, false},
           {"lag_s", s.lag_s, true},
           {"lateral_offset_mm", s.lateral_offset_mm, false},
           {"wobble_mm", s.wobble_mm, false},
           {"wobble_hz", s.wobble_hz, false},
           {"tilt_rad", s.tilt_rad, false},
           {"noise_mm", s.noise_mm, false}};
  for (const auto& x : f)
    if (!std::isfinite(x.v) || x.v < 0 || (x.positive && x.v == 0))
      throw InputError(std::string("invalid follower setting ") + x.key + " = " + std::to_string(x.v) +
                       (x.positive ? ": must be > 0" : ": must be >= 0"));
}

PathFollower::PathFollower(const FollowerSettings& settings, std::uint64_t seed) : s_(settings), rng_(seed) {
  validate(s_);
  for (double& p : phase_) p = rng_.uniform(0.0, 2.0 * std::numbers::pi);
}

void point_at_arc(std::span<const Vec3> pts, std::span<const double> arc, double s, Vec3* point,
                  Vec3* tangent) noexcept {
  const std::size_t n = pts.size();
  s = std::clamp(s, 0.0, arc[n - 1]);
  // The segment [i, i+1] with arc[i] <= s < arc[i+1].
  std::size_t i = static_cast<std::size_t>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
  i = std::clamp<std::size_t>(i, 1, n - 1) - 1;
  const double len = arc[i + 1] - arc[i];
  const double t = len > 0 ? (s - arc[i]) / len : 0.0;
  const Vec3 d = pts[i + 1] - pts[i];
  *point = pts[i] + t * d;
  const double dn = d.norm();
  *tangent = dn > 0 ? Vec3(d / dn) : Vec3::UnitZ();
}

Pose PathFollower::next(const Pathway& pw, double dt) noexcept {
  Vec3 p, tan;
  point_at_arc(pw.centreline_points(), pw.arc_lengths(), s_.start_arc_mm + s_.speed_mm_s * t_, &p, &tan);
  // A lateral frame that does not twist with the tangent: project a fixed world axis out of it.
  const Vec3 ref = std::fabs(tan.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  const Vec3 n1 = (ref - ref.dot(tan) * tan).normalized();
  const Vec3 n2 = tan.cross(n1);

  // Smoothed noise (first-order filtered white noise, ~1 s correlation).
  const double a = std::min(1.0, dt / 0.5);
  noise_ += a * (Vec3(rng_.normal(), rng_.normal(), rng_.normal()) * s_.noise_mm * 3.0 - noise_);
  tilt_noise_ += a * (Vec3(rng_.normal(), rng_.normal(), 0.0) * s_.tilt_rad - tilt_noise_);
  const double w = 2.0 * std::numbers::pi * s_.wobble_hz * t_;
  const double u = s_.lateral_offset_mm + s_.wobble_mm * std::sin(w + phase_[0]) + noise_.x();
  const double v = s_.wobble_mm * 0.7 * std::sin(1.37 * w + phase_[1]) + noise_.y();
  const Vec3 aim_p = p + u * n1 + v * n2;

  // Orientation: ring axis along the tangent, tilted about the two lateral axes.
  const Quat along = shortest_arc(Vec3::UnitZ(), tan);
  const double t1 = s_.tilt_rad * std::sin(0.8 * w + phase_[2]) + tilt_noise_.x();
  const double t2 = s_.tilt_rad * std::sin(1.13 * w + phase_[3]) + tilt_noise_.y();
  const Quat aim_q = (exp_map(t1 * n1 + t2 * n2) * along).normalized();

  if (!started_) {
    tool_.p = aim_p;
    tool_.q = aim_q;
    started_ = true;
  } else {
    // The lag: the tool moves a fraction dt/lag of the way to the aim each tick.
    const double k = std::min(1.0, dt / s_.lag_s);
    tool_.p += k * (aim_p - tool_.p);
    if (tool_.q.dot(aim_q) < 0) tool_.q.coeffs() = -tool_.q.coeffs();
    tool_.q = tool_.q.slerp(k, aim_q).normalized();
  }
  t_ += dt;
  return tool_;
}

}  // namespace sh
