#include "steadyhand/devices/haptic/haptic_snapshot.hpp"

#include "steadyhand/engine/closest_point.hpp"
#include "steadyhand/engine/spline.hpp"

#include <algorithm>
#include <cmath>

namespace sh {

void fill_from_session(HapticSnapshot& s, const Session& session) noexcept {
  const TickOutput& out = session.last();
  s.valid = true;
  s.tick = out.tick;
  s.tool = out.tool;
  s.target = out.target;
  s.constraint_wrench = out.wrench;
  s.contact = out.contact;
  s.phase = out.phase;
  s.method = session.model().method;
  s.closest_segment = out.closest.segment;
  s.closest_t = out.closest.t;
  s.has_target = out.closest.segment >= 0;
  s.threaded = out.threaded;
  s.paused = out.paused;
  s.input_fault = out.fault;
  s.metrics = session.metrics();
  const auto ctrl = session.pathway().control_points();
  const std::size_t n = std::min(ctrl.size(), s.control_points.size());
  std::copy(ctrl.begin(), ctrl.begin() + static_cast<std::ptrdiff_t>(n), s.control_points.begin());
  s.control_point_count = static_cast<int>(n);
}

SnapshotWire snapshot_wire(const HapticSnapshot& s, const PathwaySpec& spec) {
  SnapshotWire w;
  const int k = std::clamp(s.control_point_count, 0, HapticSnapshot::kMaxControlPoints);
  if (k < 2 || spec.segments < 1) return w;
  const std::span<const Vec3> ctrl(s.control_points.data(), static_cast<std::size_t>(k));
  w.centreline.resize(static_cast<std::size_t>(spec.segments) + 1);
  spline_sample(ctrl, spec.tension, w.centreline);
  if (s.closest_segment < 0 || s.closest_segment >= spec.segments) return w;
  std::vector<double> arc(w.centreline.size());
  cumulative_arc_length(w.centreline, arc);
  // Session::progress's arithmetic (Pathway::arc_length_at) over the same points: the same bits.
  const auto j = static_cast<std::size_t>(s.closest_segment);
  const Vec3 &a = w.centreline[j], &b = w.centreline[j + 1];
  const double dx = b.x() - a.x(), dy = b.y() - a.y(), dz = b.z() - a.z();
  const double at = arc[j] + s.closest_t * std::sqrt(dx * dx + dy * dy + dz * dz);
  const double len = arc.back();
  w.progress = len > 0 ? std::clamp(at / len, 0.0, 1.0) : 0.0;
  return w;
}

}  // namespace sh
