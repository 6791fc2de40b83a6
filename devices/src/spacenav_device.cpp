#include "steadyhand/devices/spacenav_device.hpp"
#include "steadyhand/base/errors.hpp"

#include <poll.h>
#include <spnav.h>
#include <sys/socket.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>

namespace sh {

namespace {
// libspnav keeps one global connection.
std::atomic<bool> g_spnav_open{false};
}  // namespace

void validate(const SpnavMapping& m) {
  auto bad = [](const char* what, double v) {
    throw InputError(std::string("spacenav mapping: ") + what + " out of range (got " + std::to_string(v) + ")");
  };
  if (!(m.mm_s_per_count > 0 && std::isfinite(m.mm_s_per_count))) bad("mm_s_per_count", m.mm_s_per_count);
  if (!(m.rad_s_per_count > 0 && std::isfinite(m.rad_s_per_count))) bad("rad_s_per_count", m.rad_s_per_count);
  if (m.dead_zone_counts < 0) bad("dead_zone_counts", m.dead_zone_counts);
  if (!(m.max_dt_s > 0 && std::isfinite(m.max_dt_s))) bad("max_dt_s", m.max_dt_s);
}

HandTwist spnav_twist(const SpnavMapping& m, const ViewFrame& view, const SpnavMotion& c) noexcept {
  auto dz = [&](int v) { return std::abs(v) <= m.dead_zone_counts ? 0.0 : static_cast<double>(v); };
  HandTwist t;
  t.v = m.mm_s_per_count * (dz(c[0]) * view.right + dz(c[1]) * view.up + dz(c[2]) * view.forward);
  t.w = m.rad_s_per_count * (dz(c[3]) * view.right + dz(c[4]) * view.up + dz(c[5]) * view.forward);
  return t;
}

SpacenavDevice::SpacenavDevice(const SpnavMapping& m, const ViewFrame& view, const Pose& home)
    : InteractiveDevice(home), m_((validate(m), m)), view_(view) {
  // The caller closes one before it opens the next (RunController::prepare resets the run first).
  SH_DEMAND(!g_spnav_open.exchange(true), "already open (libspnav allows one connection per process)");
  if (spnav_open() == -1) {
    g_spnav_open.store(false);
    throw InputError(kNoSpacenavd);
  }
}

SpacenavDevice::~SpacenavDevice() {
  spnav_close();
  g_spnav_open.store(false);
}

DeviceCapabilities SpacenavDevice::capabilities() const noexcept {
  return {.name = "spacenav", .input = InputKind::HandTarget};  // 6 DOF sensed, none actuated
}

const char* SpacenavDevice::fault_message() const noexcept {
  return connected_ ? "" : "spacenav: spacenavd closed the connection (restart it and the game)";
}

void SpacenavDevice::update(double dt_s) noexcept {
  if (!connected_) return;
  // libspnav cannot tell "no event" from "daemon gone": a readable socket with nothing to read
  // (peek returns 0) is the daemon's hang-up.
  pollfd p{spnav_fd(), POLLIN, 0};
  char peek = 0;
  if (p.fd < 0 || (::poll(&p, 1, 0) > 0 &&
                   ((p.revents & (POLLHUP | POLLERR)) != 0 || ::recv(p.fd, &peek, 1, MSG_PEEK | MSG_DONTWAIT) == 0))) {
    connected_ = false;
    motion_ = {};
    publish(hand(), 0, DeviceFault::Disconnected);
    return;
  }
  bool recentre = false;
  spnav_event ev;
  // Bounded: a frame never spends more than this draining a flood.
  for (int i = 0; i < 1024 && spnav_poll_event(&ev) != 0; ++i) {
    if (ev.type == SPNAV_EVENT_MOTION) {
      motion_ = {ev.motion.x, ev.motion.y, ev.motion.z, ev.motion.rx, ev.motion.ry, ev.motion.rz};
    } else if (ev.type == SPNAV_EVENT_BUTTON) {
      if (ev.button.bnum == 0 && ev.button.press) recentre = true;
      if (ev.button.bnum == 1) buttons_ = ev.button.press ? 1U : 0U;
    }
  }
  const double dt = std::isfinite(dt_s) ? std::clamp(dt_s, 0.0, m_.max_dt_s) : 0.0;
  publish(recentre ? home() : integrate_hand(hand(), spnav_twist(m_, view_, motion_), dt), buttons_);
}

}  // namespace sh
