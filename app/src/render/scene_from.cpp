#include "steadyhand/app/render/scene_from.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sh::render {

namespace {
std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
Eigen::AlignedBox3d reach(const PathwaySpec& spec) {
  Eigen::AlignedBox3d box;
  for (const Vec3& p : spec.points) box.extend(p);
  const double b = spec.walk.bound_mm;
  box.min() -= Vec3::Constant(b);
  box.max() += Vec3::Constant(b);
  return box;
}
std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

Camera default_camera(const PathwaySpec& spec, int width, int height) {
  const Eigen::AlignedBox3d box = reach(spec);
  Camera c;
  const Vec3 size = box.sizes();
  // Look at the middle of the reachable box, from the front (−y) and above, so that the wire's
  // length runs across the screen and its shadow on the floor is visible below it.
  c.centre = box.center() - Vec3(0.0, 0.0, 0.25 * size.z());
  const Vec3 dir = Vec3(0.0, -1.0, 0.62).normalized();
  const double aspect = double(std::max(width, 1)) / double(std::max(height, 1));
  const double t = std::tan(c.fov_y_rad / 2.0);
  // The HUD panel covers the left ~28 % of a 16:9 view: shift the image right by half of it.
  const double panel = std::clamp(2.0 * 360.0 * (double(height) / 720.0) / double(std::max(width, 1)), 0.0, 0.6);
  c.shift_x = panel / 2.0;
  // The nearest distance at which every corner of the reachable box projects inside the view
  // right of the panel (bisection: the projected extent shrinks monotonically with distance).
  const Vec3 f = -dir, r = f.cross(Vec3::UnitZ()).normalized(), u = r.cross(f);
  auto fits = [&](double dist) {
    const Vec3 eye = c.centre + dir * dist;
    for (int k = 0; k < 8; ++k) {
      const Vec3 p = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k)) - eye;
      const double z = p.dot(f);
      if (z <= c.near_mm) return false;
      const double x = p.dot(r) / (z * t * aspect) + c.shift_x, y = p.dot(u) / (z * t);
      if (x < -1.0 + panel + 0.02 || x > 0.97 || std::abs(y) > 0.92) return false;
    }
    return true;
  };
  double lo = 1.0, hi = 20000.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? hi : lo) = mid;
  }
  c.eye = c.centre + dir * hi;
  c.far_mm = hi * 4.0 + 1000.0;
  return c;
}

double default_floor_z(const PathwaySpec& spec, double wire_radius_mm) {
  return reach(spec).min().z() - wire_radius_mm - 25.0;
}

Scene scene_from(const Session& session, const TickOutput& out, const HudContext& hud, int width, int height) {
  const SessionConfig& cfg = session.config();
  Scene s;
  s.width = width;
  s.height = height;
  const auto pts = session.pathway().centreline_points();
  s.wire.assign(pts.begin(), pts.end());
  s.wire_radius_mm = cfg.collision.wire_radius;
  s.ring_inner_radius_mm = cfg.collision.ring_inner_radius;
  s.ring_tube_radius_mm = cfg.collision.ring_tube_radius;
  s.contact = out.contact.contact;
  s.ring = out.tool;
  s.target = out.target;
  s.show_target = out.closest.segment >= 0;
  s.camera = default_camera(cfg.pathway, width, height);
  s.floor_z_mm = default_floor_z(cfg.pathway, s.wire_radius_mm);
  const Eigen::AlignedBox3d box = reach(cfg.pathway);
  const double m = 70.0;
  s.floor_rect[0] = box.min().x() - m;
  s.floor_rect[1] = box.min().y() - m;
  s.floor_rect[2] = box.max().x() + m;
  s.floor_rect[3] = box.max().y() + m;

  const std::string method = hud.blind ? "blind" : std::string(method_name(cfg.method));
  s.title = method + "  \u00b7  " + cfg.pathway.name;
  if (!hud.status.empty())
    s.status = hud.status;
  else if (out.paused)
    s.status = "PAUSED";
  else
    s.status = upper(phase_name(out.phase)) + (out.contact.contact ? "  \u00b7  CONTACT" : "");

  const double dt = session.model().params.dt;
  const Metrics& mt = session.metrics();
  s.hud.push_back({"time", fmt("%.2f s", double(mt.traversal_ticks) * dt)});
  s.hud.push_back({"separation", out.contact.beyond_range
                                     ? "> " + fmt("%.0f mm", cfg.collision.max_separation)
                                     : fmt("%.2f mm", out.contact.separation)});
  s.hud.push_back({"contact", fmt("%.1f %%", mt.contact_percent())});
  s.hud.push_back({"haptic rate", std::isfinite(hud.haptic_rate_hz) ? fmt("%.0f Hz", hud.haptic_rate_hz) : "\u2013"});
  const double f = out.wrench.force.norm(), tq = out.wrench.torque.norm();
  const double fmax = std::max(cfg.params.f_c * 1.5, 1e-9), tmax = std::max(cfg.params.tau_c * 1.5, 1e-9);
  s.gauges.push_back({"progress", fmt("%.0f %%", 100.0 * out.progress), out.progress, 2.0});
  s.gauges.push_back({"force", fmt("%.2f N", f), f / fmax, cfg.params.f_c / fmax});
  s.gauges.push_back({"torque", fmt("%.1f N\u00b7mm", tq), tq / tmax, cfg.params.tau_c / tmax});
  s.hint = "H: help";
  return s;
}

}  // namespace sh::render
