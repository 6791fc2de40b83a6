#pragma once
/// One headless session driven by a scripted participant: what `steadyhand participant` and the
/// study run.
#include "steadyhand/devices/participant.hpp"
#include "steadyhand/engine/session.hpp"

#include <cstdint>

namespace sh {

/// The seed of participant `index`'s own randomness (tremor, depth noise, attention) in a session
/// seeded `seed`: the same for every pathway and method, so methods are compared on the same
/// behaviour.
std::uint64_t participant_seed(std::uint64_t seed, std::uint64_t index) noexcept;

struct ParticipantRunResult {
  std::uint64_t ticks = 0;
  Phase phase = Phase::Waiting;
  Metrics metrics;
  std::uint64_t final_state_hash = 0;
};

/// Runs `config` (its input forced to InputKind::HandTarget) with a participant of `params` and
/// `seed` until it completes or times out (config.rules.timeout_s). Throws InputError
/// for an invalid configuration or parameters.
ParticipantRunResult run_participant(SessionConfig config, const ParticipantParams& params, std::uint64_t seed);

}  // namespace sh
