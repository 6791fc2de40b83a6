#pragma once
/// The game's stepped mode (`play --ticks-per-frame N`): no haptic thread; the main thread runs
/// the haptic thread's own tick (HapticTick, untimed) N times a frame, so frames are reproducible.
#include "steadyhand/devices/haptic/haptic_tick.hpp"

namespace sh {

/// Runs up to `ticks` ticks, fewer when the session finishes. The first tick run takes `pending`
/// (a pause or resume asked for since the last frame), which is then cleared; every record goes
/// to `on_tick(const HapticTickRecord&)`. Returns the ticks run.
template <class OnTick>
int run_stepped_frame(HapticTick& tick, int ticks, Command& pending, OnTick&& on_tick) {
  int n = 0;
  for (; n < ticks && !tick.session().finished(); ++n) {
    const Command command = pending;
    pending = {};
    on_tick(tick.run(command));
  }
  return n;
}

}  // namespace sh
