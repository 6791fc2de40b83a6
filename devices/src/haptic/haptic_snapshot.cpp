#include "steadyhand/devices/haptic/haptic_snapshot.hpp"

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
  s.progress = session.progress();
  s.has_target = out.closest.segment >= 0;
  s.threaded = out.threaded;
  s.paused = out.paused;
  s.input_fault = out.fault;
  s.metrics = session.metrics();
  // The centreline, evenly subsampled when it has more points than the snapshot holds.
  const auto pts = session.pathway().centreline_points();
  const std::size_t n = pts.size();
  constexpr std::size_t cap = HapticSnapshot::kMaxCentrelinePoints;
  if (n <= cap) {
    for (std::size_t i = 0; i < n; ++i) s.centreline[i] = pts[i];
    s.centreline_count = static_cast<int>(n);
  } else {
    for (std::size_t i = 0; i < cap; ++i) s.centreline[i] = pts[i * (n - 1) / (cap - 1)];
    s.centreline_count = static_cast<int>(cap);
  }
}

}  // namespace sh
