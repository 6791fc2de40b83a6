#include "steadyhand/devices/interactive_device.hpp"

#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/target_pose.hpp"

#include <algorithm>

namespace sh {

Pose pathway_home(const Session& session, double arc_mm) noexcept {
  const Pathway& pw = session.pathway();
  const auto arc = pw.arc_lengths();
  Vec3 point, tangent;
  point_at_arc(pw.centreline_points(), arc, std::clamp(arc_mm, 0.0, arc.back()), &point, &tangent);
  Pose home;
  home.p = point;
  home.q = shortest_arc(Vec3::UnitZ(), tangent);
  return home;
}

InteractiveDevice::InteractiveDevice(const Pose& home) noexcept : home_(home) {
  last_.pose = home;
  publish(home, 0);
}

void InteractiveDevice::feed(const SDL_Event& /*e*/) noexcept {}
void InteractiveDevice::update(double /*dt_s*/) noexcept {}

void InteractiveDevice::publish(const Pose& hand, std::uint32_t buttons, DeviceFault fault) noexcept {
  hand_ = hand;
  handover_.publish({hand.p.x(), hand.p.y(), hand.p.z(), hand.q.w(), hand.q.x(), hand.q.y(), hand.q.z(),
                     static_cast<double>(buttons), static_cast<double>(fault)});
}

DeviceSample InteractiveDevice::exchange(const Wrench& /*wrench*/) noexcept {
  Handover<9>::Value v;
  if (handover_.read(v)) {
    last_.pose.p = Vec3(v[0], v[1], v[2]);
    last_.pose.q = Quat(v[3], v[4], v[5], v[6]);
    last_.buttons = static_cast<std::uint32_t>(v[7]);
    last_.fault = static_cast<DeviceFault>(static_cast<std::uint8_t>(v[8]));
  }
  return last_;
}

}  // namespace sh
