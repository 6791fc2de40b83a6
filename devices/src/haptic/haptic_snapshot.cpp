#include "steadyhand/devices/haptic/haptic_snapshot.hpp"

#include "steadyhand/engine/centreline.hpp"

#include <algorithm>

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
  // The session's own centreline and progress arithmetic over the snapshot's control points.
  Centreline line(k, spec.segments, spec.tension);
  line.update(std::span<const Vec3>(s.control_points.data(), static_cast<std::size_t>(k)));
  const auto pts = line.points();
  w.centreline.assign(pts.begin(), pts.end());
  ClosestPoint cp;
  cp.segment = s.closest_segment;
  cp.t = s.closest_t;
  w.progress = line.progress_at(cp);
  return w;
}

}  // namespace sh
