#pragma once
/// The record of one stepped tick: what a recorder (replays/, the haptic thread) keeps of it.
#include "steadyhand/engine/session.hpp"

#include <cstdint>

namespace sh {

/// What the recorder hands over per tick: the input the step consumed, and from its output what
/// a keyframe keeps. Plain data, copied into the recorder's ring.
struct TickRecord {
  std::uint64_t tick = 0;
  TickInput input;
  std::uint64_t state_hash = 0;
  Vec3 tool_p = Vec3::Zero();  ///< tool position, mm
  Wrench wrench;               ///< N, N·mm
  double separation_mm = 0.0;
  Phase phase = Phase::Waiting;
};

/// Whether `tick` is a keyframe tick of the interval: (tick + 1) % keyframe_interval == 0. A
/// recording keeps the state hash of these (and of every chunk's last tick), and a session with
/// that hash interval computes the hash at these. keyframe_interval ≥ 1.
constexpr bool is_keyframe_tick(std::uint64_t tick, std::uint32_t keyframe_interval) noexcept {
  return (tick + 1) % keyframe_interval == 0;
}

/// The record of one stepped tick. noexcept, no allocation.
TickRecord make_tick_record(const TickInput& in, const TickOutput& out) noexcept;

}  // namespace sh
