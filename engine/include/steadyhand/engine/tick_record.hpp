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

/// The record of one stepped tick. noexcept, no allocation.
TickRecord make_tick_record(const TickInput& in, const TickOutput& out) noexcept;

}  // namespace sh
