#pragma once
/// The base of the interactive inputs (mouse, gamepad, 3-D mouse): devices whose hand target is
/// produced on the main thread (the game loop, from SDL events and once-a-frame updates) and
/// read by the haptic thread at 1 kHz. The hand-over is a lock-free seqlock (Handover): the
/// main thread publishes, exchange() reads the latest complete value — never a lock, never an
/// allocation, never a torn pose.
///
/// Game-loop use: `if (auto* d = dynamic_cast<InteractiveDevice*>(device.get()))` then, for
/// every SDL event, d->feed(event), and once per frame d->update(frame_seconds).
#include "steadyhand/devices/device.hpp"
#include "steadyhand/devices/haptic/handover.hpp"
#include "steadyhand/engine/session.hpp"

#include <cstdint>

union SDL_Event;

namespace sh {

/// The home pose of the interactive devices: on the session's centreline at arc length
/// `arc_mm` from the start (clamped to the pathway), the ring axis along the tangent — threaded,
/// as the scripted participant starts. Uses the pathway as it is now.
Pose pathway_home(const Session& session, double arc_mm) noexcept;

class InteractiveDevice : public Device {
 public:
  /// Publishes `home` as the first hand target.
  explicit InteractiveDevice(const Pose& home) noexcept;

  /// Main thread: one SDL event. Default: ignored.
  virtual void feed(const SDL_Event& e) noexcept;
  /// Main thread: once per frame, `dt_s` seconds since the last call (velocity devices
  /// integrate here). Default: nothing.
  virtual void update(double dt_s) noexcept;

  /// Haptic thread: the latest published hand target (the wrench is ignored: it acts on the
  /// simulated handle inside the session step). When the hand-over could not be read this tick
  /// (every retry met a write), the previous sample is returned.
  DeviceSample exchange(const Wrench& wrench) noexcept final;

  /// Main thread: the hand target as last published, and the home pose (re-centre), fixed at
  /// construction.
  const Pose& hand() const noexcept { return hand_; }
  const Pose& home() const noexcept { return home_; }

  /// How many hand targets were published (diagnostics, tests).
  std::uint64_t published() const noexcept { return handover_.generation(); }

 protected:
  /// Main thread: make `hand` (and `buttons`, `fault`) the value the haptic thread reads next.
  void publish(const Pose& hand, std::uint32_t buttons, DeviceFault fault = DeviceFault::None) noexcept;

 private:
  // p (3), q w x y z (4), buttons, fault: doubles represent both small integers exactly.
  Handover<9> handover_;
  Pose hand_;
  Pose home_;
  DeviceSample last_;  // haptic-thread side only
};

}  // namespace sh
