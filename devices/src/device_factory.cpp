#include "steadyhand/devices/device_factory.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/devices/follower_device.hpp"
#include "steadyhand/devices/gamepad_device.hpp"
#include "steadyhand/devices/interactive_device.hpp"
#include "steadyhand/devices/mouse_device.hpp"
#include "steadyhand/devices/participant/population.hpp"
#include "steadyhand/devices/participant/run.hpp"
#include "steadyhand/devices/scripted_device.hpp"
#include "steadyhand/devices/spacenav_device.hpp"
#include "steadyhand/devices/w5d/w5d_device.hpp"
#include "steadyhand/engine/run_loop.hpp"

#include <array>
#include <utility>

namespace sh {

namespace {

const Session& need_session(const DeviceOptions& o, const char* name) {
  SH_DEMAND(o.session != nullptr, std::string("--device ") + name + " needs DeviceOptions::session");
  return *o.session;
}

// A device's constructor checks its own settings and connection; what it finds wrong is named
// after the option that chose the device ("--device mouse: mouse mapping: …").
template <class D, class... Args>
std::unique_ptr<Device> construct(const char* name, Args&&... args) {
  try {
    return std::make_unique<D>(std::forward<Args>(args)...);
  } catch (const InputError& e) {
    throw InputError(std::string("--device ") + name + ": " + e.what());
  }
}

// The follower's randomness is its own stream of the seed (follower_seed, as in `steadyhand run`).
std::unique_ptr<Device> make_follower(const DeviceOptions& o) {
  return construct<FollowerDevice>("follower", need_session(o, "follower"), o.follower, follower_seed(o.seed));
}
std::unique_ptr<Device> make_handle_follower(const DeviceOptions& o) {
  return construct<HandleFollowerDevice>("handle-follower", need_session(o, "handle-follower"), o.follower,
                                         follower_seed(o.seed));
}

std::unique_ptr<Device> make_scripted(const DeviceOptions& o) {
  const ParticipantPopulation population;
  const auto index = static_cast<std::uint64_t>(o.participant);
  return construct<ScriptedDevice>("scripted", need_session(o, "scripted"), population.sample(o.seed, index),
                                   participant_seed(o.seed, index), index);
}
// The W5D's messages name the device themselves ("w5d 10.0.0.2: …").
std::unique_ptr<Device> make_w5d(const DeviceOptions& o) { return std::make_unique<W5dDevice>(o.w5d); }

std::unique_ptr<Device> make_mouse(const DeviceOptions& o) {
  return construct<MouseDevice>("mouse", o.mouse, o.view, pathway_home(need_session(o, "mouse"), o.home_arc_mm));
}
std::unique_ptr<Device> make_gamepad(const DeviceOptions& o) {
  return construct<GamepadDevice>("gamepad", o.gamepad, o.view,
                                  pathway_home(need_session(o, "gamepad"), o.home_arc_mm));
}
std::unique_ptr<Device> make_spacenav(const DeviceOptions& o) {
  return construct<SpacenavDevice>("spacenav", o.spnav, o.view,
                                   pathway_home(need_session(o, "spacenav"), o.home_arc_mm));
}

// One line per device.
const std::array kDevices{
    DeviceEntry{"follower", "kinematic path follower as the tool pose (no hardware, wrench ignored)",
                DeviceKind::Follower, InputKind::ToolPose, true, make_follower},
    DeviceEntry{"handle-follower", "the follower's pose as the hand target of the simulated handle",
                DeviceKind::HandleFollower, InputKind::HandTarget, true, make_handle_follower},
    DeviceEntry{"scripted", "a simulated participant (default population, --participant I) on the simulated handle",
                DeviceKind::Scripted, InputKind::HandTarget, true, make_scripted},
    DeviceEntry{"w5d", "the Entact W5D over UDP (--w5d-address A, else discovery by broadcast)", DeviceKind::W5d,
                InputKind::ToolPose, false, make_w5d},
    DeviceEntry{"mouse", "mouse and keyboard on the simulated handle (fed by the game loop)", DeviceKind::Mouse,
                InputKind::HandTarget, false, make_mouse},
    DeviceEntry{"gamepad", "an SDL game controller on the simulated handle (fed by the game loop)", DeviceKind::Gamepad,
                InputKind::HandTarget, false, make_gamepad},
    DeviceEntry{"spacenav", "a 3-D mouse via spacenavd on the simulated handle (fed by the game loop)",
                DeviceKind::Spacenav, InputKind::HandTarget, false, make_spacenav},
};

}  // namespace

std::span<const DeviceEntry> device_registry() noexcept { return kDevices; }

std::string device_names(bool simulated_only) {
  std::string s;
  for (const DeviceEntry& e : kDevices) {
    if (simulated_only && !e.simulated) continue;
    if (!s.empty()) s += ", ";
    s += e.name;
  }
  return s;
}

const DeviceEntry* device_named(std::string_view name) noexcept {
  for (const DeviceEntry& e : kDevices)
    if (name == e.name) return &e;
  return nullptr;
}

const DeviceEntry& find_device(const std::string& name) {
  if (const DeviceEntry* e = device_named(name)) return *e;
  throw InputError("--device '" + name + "': unknown device (expected one of " + device_names() + ")");
}

DeviceOptions simulated_device_options(const Session& session, std::uint64_t seed, int participant,
                                       const FollowerSettings& follower) {
  DeviceOptions d;
  d.session = &session;
  d.seed = seed;
  d.follower = follower;
  d.participant = participant;
  return d;
}

const DeviceEntry& device_entry(DeviceKind kind) noexcept {
  for (const DeviceEntry& e : kDevices)
    if (e.kind == kind) return e;
  return kDevices[0];  // every kind has its entry (DeviceRegistry test)
}

std::unique_ptr<Device> make_device(const std::string& name, const DeviceOptions& options) {
  return find_device(name).make(options);
}

}  // namespace sh
