#pragma once
#include "steadyhand/devices/w5d/w5d_device.hpp"
/// Devices by name: `--device NAME` everywhere. Each device registers one line in the table in
/// device_factory.cpp (name, summary, the input kind the session must use, a constructor).
#include "steadyhand/devices/device.hpp"
#include "steadyhand/devices/gamepad_device.hpp"
#include "steadyhand/devices/hand_motion.hpp"
#include "steadyhand/devices/mouse_device.hpp"
#include "steadyhand/devices/spacenav_device.hpp"
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/session.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace sh {

/// Everything any device may need to be built. Devices ignore what they do not use.
struct DeviceOptions {
  /// The session the device will be driven against (read-only; e.g. the follower reads its
  /// pathway). Required by the follower devices; it must outlive the device.
  const Session* session = nullptr;
  /// The device's own randomness (follower wobble, scripted participants).
  std::uint64_t seed = 1;
  FollowerSettings follower;
  /// The scripted participant: index into the default ParticipantPopulation (sampled with `seed`).
  int participant = 0;
  /// The W5D: address (empty: discover by broadcast), ports, limits, tick budget.
  W5dConfig w5d;
  /// The interactive devices (mouse, gamepad, spacenav: InteractiveDevice, fed by the main
  /// thread). Their home pose is pathway_home(*session, home_arc_mm): on the centreline this far
  /// from the start, threaded, axis along the tangent (as the scripted participant starts).
  double home_arc_mm = 15.0;
  /// The camera frame the screen directions map through (the game passes its camera's).
  ViewFrame view;
  MouseMapping mouse;
  GamepadMapping gamepad;
  SpnavMapping spnav;
};

/// The options of a simulated device (a follower, the scripted participant) driven against
/// `session`: its seed, the participant's index and the follower's settings; the rest default.
DeviceOptions simulated_device_options(const Session& session, std::uint64_t seed, int participant,
                                       const FollowerSettings& follower);

/// Which device an entry is, for the code that treats one device apart (a recording's settings,
/// the mouse's relative mode): compared as a value, never by name.
enum class DeviceKind : std::uint8_t { Follower, HandleFollower, Scripted, W5d, Mouse, Gamepad, Spacenav };

struct DeviceEntry {
  const char* name;
  const char* summary;
  DeviceKind kind;
  InputKind input;  ///< what the session's SessionConfig::input must be
  /// Nobody at it and no hardware: it makes its own poses from the session (the followers, the
  /// scripted participant), so it runs headless (`record`) and an experiment with it is a rehearsal.
  bool simulated;
  std::unique_ptr<Device> (*make)(const DeviceOptions&);
};

/// All known devices, in a fixed order.
std::span<const DeviceEntry> device_registry() noexcept;

/// "follower, handle-follower, …"; with `simulated_only`, only the simulated devices.
std::string device_names(bool simulated_only = false);

/// The entry for `name`, or nullptr.
const DeviceEntry* device_named(std::string_view name) noexcept;
/// The entry for `name`; InputError "--device 'x': unknown device (expected one of …)" otherwise.
const DeviceEntry& find_device(const std::string& name);
/// The entry of `kind`.
const DeviceEntry& device_entry(DeviceKind kind) noexcept;

/// Builds device `name`; InputError for an unknown name or an invalid option, ProgramError when
/// a device that needs options.session is given none.
std::unique_ptr<Device> make_device(const std::string& name, const DeviceOptions& options);

}  // namespace sh
