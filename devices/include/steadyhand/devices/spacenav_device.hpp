#pragma once
/// A 3-D mouse (3Dconnexion SpaceNavigator & co.) through libspnav and the spacenavd daemon →
/// hand target (InputKind::HandTarget). Its 6-DOF deflection is a hand velocity, integrated with
/// integrate_hand() once per frame on the main thread (update(dt), which polls spacenavd without
/// blocking); the haptic thread reads the latest hand.
///
/// spacenavd reports deflections in counts (about ±350 at full deflection with its default
/// sensitivity 1) in its own frame: x right, y up, z into the screen (the cap pushed away), and
/// rotations rx, ry, rz about those axes in the sense libspnav's spnav_posrot_moveobj() applies
/// them. Mapping (ViewFrame right/up/forward):
///
///   | 3-D mouse                     | hand velocity                                       |
///   |-------------------------------|-----------------------------------------------------|
///   | translation (x, y, z) counts  | v = mm_s_per_count · (x·right + y·up + z·forward)   |
///   | rotation (rx, ry, rz) counts  | w = rad_s_per_count · (rx·right + ry·up + rz·forward)|
///   | button 0 press                | hand = home (re-centre)                             |
///   | button 1 held                 | buttons bit 0 (primary)                             |
///
/// A deflection holds until spacenavd reports the next one (it reports changes, and zero on
/// release). The connection is libspnav's single global one: one SpacenavDevice at a time.
/// spacenavd's socket: $SPNAV_SOCKET, else /etc/spnavrc's `socket`, else /var/run/spnav.sock.
#include "steadyhand/devices/hand_motion.hpp"
#include "steadyhand/devices/interactive_device.hpp"

#include <array>
#include <cstdint>

namespace sh {

/// The scales of the 3-D mouse mapping.
struct SpnavMapping {
  double mm_s_per_count = 0.15;    ///< hand speed per count, mm/s (≈ 50 mm/s at full deflection)
  double rad_s_per_count = 0.003;  ///< hand rotation rate per count, rad/s (≈ 1 rad/s)
  int dead_zone_counts = 0;        ///< |count| ≤ this reads as 0 (spacenavd has its own), ≥ 0
  double max_dt_s = 0.1;           ///< a longer frame is integrated as this long, s, > 0
};

/// Throws InputError naming the first setting out of range.
void validate(const SpnavMapping& m);

/// One motion report: x, y, z, rx, ry, rz counts.
using SpnavMotion = std::array<int, 6>;

/// The hand velocity for a motion report.
HandTwist spnav_twist(const SpnavMapping& m, const ViewFrame& view, const SpnavMotion& motion) noexcept;

/// The one-line message when spacenavd cannot be reached.
inline constexpr const char* kNoSpacenavd = "no spacenavd: install and start spacenavd, and connect a 3-D mouse";

/// name "spacenav", InputKind::HandTarget, 6 sensed and 0 actuated DOF.
class SpacenavDevice final : public InteractiveDevice {
 public:
  /// Connects to spacenavd (spnav_open). Throws InputError with kNoSpacenavd when it is not
  /// running, or for an invalid mapping; ProgramError when another SpacenavDevice is open.
  SpacenavDevice(const SpnavMapping& m, const ViewFrame& view, const Pose& home);
  ~SpacenavDevice() override;
  SpacenavDevice(const SpacenavDevice&) = delete;
  SpacenavDevice& operator=(const SpacenavDevice&) = delete;

  DeviceCapabilities capabilities() const noexcept override;
  /// Drains spacenavd's pending events without blocking, then integrates the latest deflection.
  void update(double dt_s) noexcept override;
  const char* fault_message() const noexcept override;

  /// The latest deflection (main thread).
  const SpnavMotion& motion() const noexcept { return motion_; }

 private:
  SpnavMapping m_;
  ViewFrame view_;
  SpnavMotion motion_{};
  std::uint32_t buttons_ = 0;
  bool connected_ = true;
};

}  // namespace sh
